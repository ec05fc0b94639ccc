"""On inputs with known answers: threshold strains (analysis.observables.jamming)."""

import numpy as np
import pytest

from analysis.observables.jamming import (
    isostatic_transition,
    jamming_transition,
    percolation_transition,
)

# --- jamming thresholds --------------------------------------------------------------------------

def test_jamming_transition_on_synthetic_steps():
    strain = np.linspace(0, 1, 101)
    f = np.where(strain < 0.2, 1e-12, 1.0 + 0.1 * np.sin(30 * strain))
    t = jamming_transition(strain, f)
    assert t.kind == "found" and t.strain == pytest.approx(0.2)
    f_nan = np.where(strain < 0.3, np.nan, 2.0)        # unsolved frames before the jump
    assert jamming_transition(strain, f_nan).strain == pytest.approx(0.3)
    assert jamming_transition(strain, np.ones(101)).kind == "from-start"
    assert jamming_transition(strain, np.zeros(101)).kind == "never"


def test_isostatic_transition():
    strain = np.linspace(0, 1, 11)
    assert isostatic_transition(strain, 3.0 + 2 * strain, 3).strain == pytest.approx(0.5)
    assert isostatic_transition(strain, np.full(11, 4.5), 3).kind == "from-start"
    assert isostatic_transition(strain, np.full(11, 3.0), 2).kind == "from-start"
    assert isostatic_transition(strain, np.zeros(11), 2).kind == "never"


def test_percolation_transition_counts_unknown_frames_as_not_percolating():
    strain = np.linspace(0, 1, 6)
    assert percolation_transition(strain, [0, np.nan, 0, 1, 0, 1]).strain == pytest.approx(0.6)
    assert percolation_transition(strain, [1, 0, 0, 0, 0, 0]).kind == "from-start"
    assert percolation_transition(strain, [np.nan] * 6).kind == "never"
