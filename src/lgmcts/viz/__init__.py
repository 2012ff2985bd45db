"""Pictures of scenes, goals and sampling distributions (matplotlib, rendered with Agg).

Figures are built with :class:`matplotlib.figure.Figure` directly, never pyplot, so
importing or using this package changes no global matplotlib state.

* :mod:`lgmcts.viz.scene_plot`: the table from above in the robot view (+x up the page,
  +y to the left), footprints, ids, names, colours, stacks, goal overlays, move arrows.
* :mod:`lgmcts.viz.prior_plot`: ``f_prior``, ``f_free`` and their product for a goal's
  next member (paper Fig. 4) and the prior as members are placed (paper Fig. 3).
"""

from lgmcts.viz.scene_plot import (
    color_of,
    draw_footprint,
    draw_goal,
    draw_goals,
    draw_move_arrow,
    draw_objects,
    draw_scene,
    new_figure,
    save_scene_png,
    setup_table_axes,
    to_page,
)


def __getattr__(name):  # prior pictures need lgmcts.patterns; load them on first use
    if name in ("PriorPanels", "draw_density", "prior_panels", "sample_members", "save_prior_png",
                "save_prior_sequence_png"):
        from lgmcts.viz import prior_plot  # deferred: the prior plots pull in free space and the priors

        return getattr(prior_plot, name)
    raise AttributeError(f"module 'lgmcts.viz' has no attribute {name!r}")


__all__ = [
    "PriorPanels", "color_of", "draw_density", "draw_footprint", "draw_goal", "draw_goals", "draw_move_arrow",
    "draw_objects", "draw_scene", "new_figure", "prior_panels", "sample_members", "save_prior_png",
    "save_prior_sequence_png", "save_scene_png", "setup_table_axes", "to_page",
]
