"""An NLP kept with its solver, to solve the same problem again with new parameter values.

>>> from judo.interesso.solving.built import Built
>>> Built.__name__
'Built'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interesso.points import Points
from judo.interesso.transcription.mapping import NLP, Transcription

if TYPE_CHECKING:
    from judo.interesso.methods.discretisation import Discretisation

__all__ = ["Built"]


@dataclass
class Built:
    """An NLP as transcribed and the CasADi solver made for it, kept to solve the same
    problem again when only its parameters' values changed (``Problem.parameters``): their
    columns' bounds are set to the new values, and the solve starts from ``z``.

    >>> from judo.interesso.solving.built import Built
    >>> Built.__dataclass_fields__.keys() >= {"nlp", "transcription", "function", "z"}
    True
    """

    method: Discretisation  # the method the NLP was transcribed with
    family: type[Points]
    meshes: list[Mesh]  # the meshes it was transcribed on (free boundaries where they started)
    nlp: NLP
    transcription: Transcription
    function: Any
    z: np.ndarray

    def matches(self, method: Discretisation, family: type[Points], meshes: list[Mesh]) -> bool:
        """Whether a solve with ``method`` and ``family`` on ``meshes`` is this NLP's."""
        return self.method == method and self.family is family and self.meshes == list(meshes)
