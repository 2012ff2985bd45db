"""Patterns: parametric priors (paper IV-B), success checks, the registry and goal validation.

Importing this package registers the built-in patterns line, circle, rectangle, tower,
spatial and keep in the default registry.

>>> from lgmcts.patterns import get_pattern, pattern_names
>>> pattern_names()
['line', 'circle', 'rectangle', 'tower', 'spatial', 'keep']
>>> get_pattern("circle").min_objects
3
"""

from lgmcts.patterns.base import CheckResult, PatternSpec, PriorContext
from lgmcts.patterns.circle import (
    CIRCLE_MAX_GAP_FACTOR,
    CIRCLE_MIN_RADIUS_M,
    CIRCLE_TOL_M,
    CirclePattern,
    check_circle,
)
from lgmcts.patterns.curve import PRIOR_NOISE_SIGMA_M, SPACING_CLEARANCE_M, CurvePattern
from lgmcts.patterns.keep import KEEP_TOL_M, KEEP_YAW_TOL_RAD, KeepPattern, check_keep, immovable_ids
from lgmcts.patterns.line import LINE_TOL_M, LinePattern, check_line
from lgmcts.patterns.rectangle import RECT_MIN_SIDE_M, RECT_TOL_M, RectanglePattern, check_rectangle, fit_rectangle
from lgmcts.patterns.registry import (
    DEFAULT_REGISTRY,
    PatternRegistry,
    get_pattern,
    pattern_names,
    register_pattern,
)
from lgmcts.patterns.spatial import (
    RELATION_PHRASES,
    SPATIAL_MAX_ANGLE_RAD,
    SPATIAL_MAX_GAP_M,
    SpatialPattern,
    canonical_relation,
    check_spatial,
    relation_direction,
)
from lgmcts.patterns.success import SuccessReport, check_goal, check_goals
from lgmcts.patterns.tower import TOWER_TOL_M, TowerPattern, check_tower
from lgmcts.patterns.validate import validate_goals

for _spec in (LinePattern(), CirclePattern(), RectanglePattern(), TowerPattern(), SpatialPattern(), KeepPattern()):
    if _spec.name not in DEFAULT_REGISTRY:
        register_pattern(_spec)
del _spec

__all__ = [
    "CIRCLE_MAX_GAP_FACTOR", "CIRCLE_MIN_RADIUS_M", "CIRCLE_TOL_M", "CheckResult", "CirclePattern", "CurvePattern",
    "DEFAULT_REGISTRY", "KEEP_TOL_M", "KEEP_YAW_TOL_RAD", "KeepPattern", "LINE_TOL_M", "LinePattern", "PRIOR_NOISE_SIGMA_M", "PatternRegistry", "PatternSpec",
    "PriorContext", "RECT_MIN_SIDE_M", "RECT_TOL_M", "RELATION_PHRASES", "RectanglePattern", "SPACING_CLEARANCE_M",
    "SPATIAL_MAX_ANGLE_RAD", "SPATIAL_MAX_GAP_M", "SpatialPattern", "SuccessReport", "TOWER_TOL_M", "TowerPattern",
    "canonical_relation", "check_circle", "check_goal", "check_goals", "check_line", "check_rectangle",
    "check_keep", "check_spatial", "check_tower", "immovable_ids", "fit_rectangle", "get_pattern", "pattern_names", "register_pattern",
    "relation_direction", "validate_goals",
]
