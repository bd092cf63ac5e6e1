"""Assembled Hermite elements on a Winkler bed converge to the closed form (notebook 02).

Theory (Douglas and Dupont 1974, nodal superconvergence): with cubic elements (degree
p = 3) on a fourth-order problem (2m = 4), the error at the nodes falls as
h^(2(p + 1 - m)) = h^4.  The discrete-support track differs from the smeared Winkler bed
by a model error that does not fall with refinement.
"""
from dataclasses import replace

import numpy as np
import pytest

from railedu import boef
from railedu.presets import winkler_teaching_track, zakeri2020_track
from railedu.track import assemble_track, static_point_stiffness_N_per_m

WINKLER = winkler_teaching_track()            # 002 rail on the track modulus of 002's supports
X_LOAD = WINKLER.sleeper_x_m(30)              # 002: the 30th sleeper, mid-track


def deflection_per_N(track, x_m):
    return 1.0 / static_point_stiffness_N_per_m(assemble_track(track), x_m)


def test_error_under_the_load_falls_as_h_to_the_fourth():
    exact = boef.max_static_deflection_m(1.0, WINKLER.rail.EI_Nm2, WINKLER.winkler_modulus_N_per_m2)
    per_bay = np.array([1, 2, 4, 8])
    err = np.array([abs(deflection_per_N(replace(WINKLER, elements_per_bay=n), X_LOAD) / exact - 1)
                    for n in per_bay])
    rate = -np.polyfit(np.log(per_bay), np.log(err), 1)[0]
    assert 3.7 < rate < 4.3
    assert err[-1] < 1e-6       # 8 elements per 0.6 m bay: 0.075 m ~ L_c / 10


def test_discrete_supports_differ_from_the_winkler_bed_by_a_model_error():
    # 002 track: 0.6 m spacing against a characteristic length of ~0.8 m, so smearing the
    # supports into a bed is good to about 1 %; the sign flips between sleeper and mid-bay
    refined = replace(WINKLER, elements_per_bay=8)
    discrete = zakeri2020_track(elements_per_bay=8)
    over = deflection_per_N(discrete, X_LOAD) / deflection_per_N(refined, X_LOAD) - 1
    mid = deflection_per_N(discrete, X_LOAD + 0.3) / deflection_per_N(refined, X_LOAD + 0.3) - 1
    assert -0.02 < over < 0.0 < mid < 0.02
    # the difference does not vanish under refinement: it is the model, not the mesh
    coarse = zakeri2020_track(elements_per_bay=2)
    mid_coarse = deflection_per_N(coarse, X_LOAD + 0.3) / deflection_per_N(replace(WINKLER, elements_per_bay=2), X_LOAD + 0.3) - 1
    assert mid_coarse == pytest.approx(mid, rel=0.05)
