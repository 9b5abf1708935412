"""The element protocol in one import: the names of :mod:`.protocol` (the abstract element,
its build context and reports), :mod:`.faces` (Taylor and first-harmonic faces, cycles),
:mod:`.fields` (schema helpers of point elements) and :mod:`.packing` (the compiled kernels'
parameter groups), re-exported for the element types and the code that handles them.
"""

from __future__ import annotations

from .faces import (
    HARMONIC_POINTS,
    HIGHEST_HARMONIC,
    Cycle,
    HarmonicFace,
    TaylorFace,
    harmonic_basis,
    harmonics_of,
    rank_one_stiffness,
    sampled_face,
    samples,
    stateless,
)
from .fields import point_coordinates, point_fields
from .packing import finite_or_huge, group_type, stack_packs
from .protocol import (
    PLACEMENT,
    BuildContext,
    LoopExtras,
    NonlinearElement,
    ParameterField,
    same_law,
)

__all__ = ["HARMONIC_POINTS", "HIGHEST_HARMONIC", "PLACEMENT", "BuildContext", "Cycle",
           "HarmonicFace", "LoopExtras", "NonlinearElement", "ParameterField", "TaylorFace",
           "finite_or_huge", "group_type", "harmonic_basis", "harmonics_of", "point_coordinates",
           "point_fields", "rank_one_stiffness", "same_law", "sampled_face", "samples",
           "stack_packs", "stateless"]
