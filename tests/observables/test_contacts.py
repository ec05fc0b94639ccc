import numpy as np

from analysis.observables.contacts import contact_number, rattlers


def test_iterative_rattler_removal_2d():
    # K4 (every site 3 contacts: kept in 2D) with a chain 3-4-5-6 hanging off it:
    # 4 and 5 have 2 contacts, 6 has 1, so the chain peels off; site 3 then has 3.
    k4 = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    chain = [(3, 4), (4, 5), (5, 6)]
    c = np.array(k4 + chain)
    mask = rattlers(7, c, dim=2)
    assert mask.tolist() == [False] * 4 + [True] * 3
    zc = contact_number(7, c, dim=2)
    assert zc.z == 3.0 and zc.n_contacts == 6 and zc.n_rattlers == 3
    assert zc.z_all == 2 * 9 / 7


def test_removal_cascades_where_single_pass_does_not():
    # A ring of 6 sites each with 3 contacts in 3D (needs 4): everything is a rattler,
    # and a square pyramid apex with 4 contacts whose base sites have 3 falls with them.
    ring = [(k, (k + 1) % 6) for k in range(6)] + [(0, 3), (1, 4), (2, 5)]
    apex = [(6, 0), (6, 1), (6, 2), (6, 3)]
    c = np.array(ring + apex)
    zc = contact_number(7, c, dim=3)
    assert zc.z == 0.0 and zc.n_rattlers == 7
    deg = np.bincount(c.ravel())
    assert zc.z_single_pass == deg[deg >= 4].mean() > 0


def test_no_contacts():
    zc = contact_number(5, np.zeros((0, 2), int), dim=3)
    assert zc.z == 0.0 and zc.z_all == 0.0 and zc.n_rattlers == 5
