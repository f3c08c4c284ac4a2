"""A fleet's trajectory in memory: what ``Fleet.step(..., record_every=k)`` returns."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class History:
    """Samples of a fleet every ``record_every`` steps, the start included (as MSS's ``simData``).

    Attributes
    ----------
    t : ndarray, shape (k,)
        Sample times, s.
    state : ndarray, shape (k, n, nx)
        States in the model's units and order (``state_names``).
    eta : ndarray, shape (k, n, 6)
        Pose [x y z phi theta psi] in {n} (m, rad).
    nu : ndarray, shape (k, n, 6)
        Velocity [u v w p q r] in {b} (m/s, rad/s).
    inputs : ndarray, shape (k, n, nu)
        The commands held when the sample was taken (over the step that ended there; at the start,
        the initial ones), in the model's input order (``input_names``).
    state_names, input_names : list of str
        The model's names of the state and input columns.

    Examples
    --------
    >>> from vesselsim import Fleet
    >>> h = Fleet("mariner", n=2, dt=0.1).step(u=[0.1], steps=100, record_every=10)
    >>> h.t.shape, h.state.shape, h.eta.shape
    ((11,), (11, 2, 7), (11, 2, 6))
    """

    t: np.ndarray
    state: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    inputs: np.ndarray
    state_names: list[str]
    input_names: list[str]

    def __len__(self) -> int:
        return len(self.t)

    def to_dataframe(self, vessel: int = 0) -> Any:
        """One vessel's samples as a pandas DataFrame: ``t``, its states and inputs by name.

        Needs pandas (``pip install "vesselsim[pandas]"``).
        """
        import pandas as pd  # type: ignore[import-untyped]

        if not 0 <= vessel < self.state.shape[1]:
            raise IndexError(f"vessel {vessel}: the history holds vessels 0..{self.state.shape[1] - 1}")
        cols: dict[str, np.ndarray] = {"t": self.t}
        for j, name in enumerate(self.state_names):
            cols[name] = self.state[:, vessel, j]
        for j, name in enumerate(self.input_names):
            cols[name if name not in cols else f"{name}_input"] = self.inputs[:, vessel, j]
        return pd.DataFrame(cols)
