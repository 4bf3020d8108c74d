"""The contract every potential term keeps."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


class Field(ABC):
    """A potential term: ``value(q)`` of shape ``(...)`` and ``gradient(q)`` of ``(..., 2)``.

    Terms compose by addition, so a planner sees one field whatever it is made of.
    """

    @abstractmethod
    def value(self, q) -> np.ndarray:
        """U(q)."""

    @abstractmethod
    def gradient(self, q) -> np.ndarray:
        """∇U(q)."""

    def force(self, q) -> np.ndarray:
        """The artificial force, eq. (5): F = −∇U."""
        return -self.gradient(q)

    def terms(self) -> tuple[Field, ...]:
        """The terms this field is a sum of (itself, for a single term)."""
        return (self,)

    def __add__(self, other: Field) -> Sum:
        if not isinstance(other, Field):
            return NotImplemented
        return Sum(self.terms() + other.terms())


@dataclass(frozen=True)
class Sum(Field):
    """A sum of terms, eq. (1) and (4): its value and gradient are the terms' sums."""

    parts: tuple[Field, ...]

    def terms(self) -> tuple[Field, ...]:
        """The parts."""
        return self.parts

    def value(self, q) -> np.ndarray:
        """Σ U_t(q)."""
        q = np.asarray(q, dtype=float)
        total = np.zeros(q.shape[:-1])
        for part in self.parts:
            total = total + part.value(q)
        return total

    def gradient(self, q) -> np.ndarray:
        """Σ ∇U_t(q)."""
        q = np.asarray(q, dtype=float)
        total = np.zeros(q.shape)
        for part in self.parts:
            total = total + part.gradient(q)
        return total
