"""A message's subject made into text only when a message prints it.

Printing an expression folds its whole tree; the model's checks name the statement they check
(``constraint `x <= 1```) in every message they might raise, and printed it eagerly for each
check, four times a constraint, about half of the brachistochrone's model build. A
:class:`Deferred` prints it when an f-string of an error formats it, and never otherwise.

>>> from judo.model._deferred import Deferred
>>> where = Deferred("constraint `{}`", 1.5)
>>> f"{where}: no variable"
'constraint `1.5`: no variable'
"""

from __future__ import annotations

__all__ = ["Deferred"]


class Deferred:
    """``template.format(subject)``, made when formatted or printed (see the module).

    >>> from judo.model._deferred import Deferred
    >>> str(Deferred("`{}`", "x + 1"))
    '`x + 1`'
    """

    __slots__ = ("subject", "template")

    def __init__(self, template: str, subject: object) -> None:
        self.template = template
        self.subject = subject

    def __str__(self) -> str:
        return self.template.format(self.subject)

    def __format__(self, spec: str) -> str:
        return format(str(self), spec)

    def __repr__(self) -> str:
        return repr(str(self))
