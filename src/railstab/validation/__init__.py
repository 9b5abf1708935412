"""Independent implementations that the compiled paths are checked against.

- :mod:`~railstab.validation.reference_rhs`: the plain-NumPy right-hand side of the nonlinear
  model (:func:`reference_rhs`, from the elements' NumPy ``forces`` faces), integrated by SciPy
  in the tests and benchmarks;
- :mod:`~railstab.validation.element_loop`: the exact cycle of one suspension element beside
  its first-harmonic face (:func:`element_loop`, ``railstab element-loop``);
- :mod:`~railstab.validation.paper_tables`: one paper reproduced on the three methods (Alonso &
  Giménez's Tables 1 and 2 and the data of their figures, ``railstab paper``).
"""

from __future__ import annotations

from .element_loop import ElementLoop, element_loop, element_names, find_element
from .reference_rhs import ReferenceRHS, reference_rhs

__all__ = ["ElementLoop", "ReferenceRHS", "element_loop", "element_names", "find_element",
           "reference_rhs"]
