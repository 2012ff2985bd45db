"""PlannerConfig embeds one SearchConfig: the keyword API, the defaults (those of the paper and of
the earlier flat config) and typed errors with remedies."""

import dataclasses
import pickle

import pytest

from lgmcts.errors import ConfigError
from lgmcts.planner import PlannerConfig
from lgmcts.planner.config import SEARCH_KNOBS
from lgmcts.search import SearchConfig

OLD_DEFAULTS = {  # the flat PlannerConfig's defaults before the SearchConfig was embedded
    "max_iter": 10_000, "samples": 5, "ucb_c": 0.3, "cell_m": 0.005, "clearance_m": 0.003, "rejection_tries": 8,
    "relocate_prob": 0.5, "keep_prob": 0.25, "pw_c": 1.0, "pw_alpha": 0.3, "dead_after": 8, "restart_iter": 200,
    "max_actions": None, "time_budget_s": 8.0, "refine": False, "refine_iter": 2_000, "refine_time_s": None,
    "reach": None,
}


def test_defaults_are_unchanged():
    c = PlannerConfig()
    assert {k: getattr(c, k) for k in OLD_DEFAULTS} == OLD_DEFAULTS


def test_every_search_knob_is_one_field_of_the_embedded_search_config():
    assert set(SEARCH_KNOBS) == {f.name for f in dataclasses.fields(SearchConfig)} - {"max_depth"}
    assert not set(SEARCH_KNOBS) & {f.name for f in dataclasses.fields(PlannerConfig)}
    values = {"max_iter": 77, "time_budget_s": None, "ucb_c": 0.9, "pw_c": 2.0, "pw_alpha": 0.7, "dead_after": 3,
              "refine": True, "refine_iter": 11, "refine_time_s": 1.5}
    c = PlannerConfig(**values)
    for k, v in values.items():
        assert getattr(c, k) == v and getattr(c.search, k) == v
    sc = c.search_config(max_depth=9)
    assert sc == dataclasses.replace(c.search, max_depth=9)


def test_search_keywords_override_a_given_search_config_and_replace_works():
    base = SearchConfig(max_iter=5, ucb_c=2.0)
    c = PlannerConfig(search=base, max_iter=40, samples=2)
    assert (c.max_iter, c.ucb_c, c.samples) == (40, 2.0, 2)
    d = dataclasses.replace(c, max_iter=3)
    assert (d.max_iter, d.ucb_c, d.samples) == (3, 2.0, 2)
    assert dataclasses.replace(c, samples=4).search == c.search
    assert pickle.loads(pickle.dumps(c)) == c  # sent to worker processes
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.samples = 3


@pytest.mark.parametrize("kw", [{"samples": 0}, {"cell_m": 0.0}, {"clearance_m": -0.001}, {"relocate_prob": 1.5},
                                {"keep_prob": -0.1}, {"restart_iter": 0}, {"rejection_tries": -1},
                                {"max_iter": -1}, {"pw_c": 0.0}])
def test_bad_knobs_raise_config_errors_with_a_remedy(kw):
    with pytest.raises(ConfigError) as err:
        PlannerConfig(**kw)
    assert err.value.remedy and str(next(iter(kw.values()))) in str(err.value)


def test_unknown_keywords_are_refused():
    with pytest.raises(TypeError, match="max_depth"):
        PlannerConfig(max_depth=3)
