"""The benchmark suites' object catalogues (kitting shapes, household kinds); they live in
:mod:`lgmcts.scene.catalogue`, below perception, which fits the same outlines, and are re-exported here.

>>> from lgmcts.bench.objects import KITTING, kitting_shape
>>> kitting_shape("star", 0.05).type, len(KITTING)
('prism', 16)
"""

from lgmcts.scene.catalogue import (
    ELGR_ACROSS_M,
    ELGR_COLORS,
    ELGR_HEIGHT_M,
    HOUSEHOLD,
    HOUSEHOLD_COLORS,
    KITTING,
    UTENSILS,
    HouseholdKind,
    household_shape,
    kitting_shape,
)

__all__ = ["ELGR_ACROSS_M", "ELGR_COLORS", "ELGR_HEIGHT_M", "HOUSEHOLD", "HOUSEHOLD_COLORS", "KITTING", "UTENSILS",
           "HouseholdKind", "household_shape", "kitting_shape"]
