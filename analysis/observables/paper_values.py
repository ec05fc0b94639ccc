"""The paper's numbers that the claims table compares with (``PAPER``), each with where
it is stated and its verbatim quote (``QUOTES``; tests/observables/test_claims.py finds
each in the paper's text), and the densities a claim is stated for (``in_claim_range``).
Nothing else of the paper enters the verdicts."""


# The paper's numbers (main text, Methods and SI), with where they are stated.
PAPER = {
    "lower_limit_3d_inf": (0.55, "main text, Fig. 4(a), S3"),
    "lower_limit_2d_inf": (0.79, "SI, caption of the percolation probability against Z: phi >= phi_RLP = 0.79"),
    "lower_limit_2d_1": (0.81, "S10(a): phi = 0.81 at mu = 1"),
    "gamma_J_061": (0.088, "S5, derived: Z = 4 = D + 1 at gamma = 0.088, phi = 0.61 (no gamma_J is stated)"),
    "s5_points": ((0.055, 3.0), (0.088, 4.0), (0.101, 4.3), (0.175, 5.0)),  # (gamma, Z) at 0.61
    "s5_steady_z": 5.175,
    "fig5c_z": ((0.082, 2.928), "Fig. 5(c): Z = 2.928 at phi = 0.82, gamma = 0.082 (2D)"),
    "alpha_random_baseline": (41.4, "Fig. 3(a): two random vectors in the first quadrant"),
    "z_c_rigid": (2.89, "main text: system-size analysis, rigid percolation"),
    "z_c_stressed": (3.0, "main text: system-size analysis, rigid + stress percolation"),
    "mean_z_c_stressed_one": (2.858, "Methods: <Z_c> of rigid + stress percolation in one direction, phi = 0.8"),
    "cluster_exponent": (-1.75, "Fig. 5(d): n(s) ~ s^-1.75 at phi = 0.8"),
    "rigid_before_jamming": (None, "main text: rigidity percolation precedes shear jamming at any density (2D)"),
    "stressed_one_after_rigid": (None, "SI, Fig. 8: rigid + stress percolation in one direction after rigid percolation"),
    "buckling": ((1.0, 2.0), "SI, stability criteria: theta_b > 1 - 2 gamma_g"),
    "dem_at_d_plus_1": (None, "main text (Fig. 1(d), 2): at mu = 1 too, the jamming strains (BCM and DEM) "
                              "correspond to Z = 4 = D + 1; 2D: SI, caption of the mu = 1 phase diagram"),
    "dem_bcm_2d": (None, "SI, caption of the 2D mu = 1 phase diagram: BCM and DEM jamming strains close"),
    "dem_bcm_3d": (None, "main text: the jamming strains of BCM and DEM differ (protocol details of DEM)"),
    # Table 1 (SI): phi -> (gamma_g, theta, theta_b); None where the paper gives none
    "table1": {0.55: (0.4212, None, None), 0.56: (0.4232, 0.404, None), 0.57: (0.4288, 0.925, 0.366),
               0.58: (0.4341, 1.199, 0.435), 0.59: (0.443, 1.3654, 0.571), 0.61: (0.4574, 1.7242, 0.773),
               0.627: (0.46335, 1.9782, 1.164)},
}

# Where each number stands in the paper's text, verbatim (LaTeX as printed; whitespace
# aside): tests/observables/test_claims.py finds each quote in the paper and each of its
# key's numbers in its quote, so a number cannot drift from its source.
QUOTES = {
    "lower_limit_3d_inf": "above the density $\\phi=0.55$ which thus marks the lower density limi",
    "lower_limit_2d_inf": "intermediate phase for all densities $\\phi \\geq \\phi_{RLP}=0.79$",
    "lower_limit_2d_1": "which indicates that $\\phi=0.81$ is the lower density limit",
    "gamma_J_061": "{\\bf(b)} $Z = [4 - 4.3]$ and $\\gamma = [0.088 - 0.101]$",
    "s5_points": "{\\bf(a)} $Z = [3 - 4]$ and $\\gamma = [0.055 - 0.088]$, {\\bf(b)} $Z = [4 - 4.3]$ and "
                 "$\\gamma = [0.088 - 0.101]$, {\\bf(c)} $Z = [4.3 - 5]$ and $\\gamma = [0.101 - 0.175]$",
    "s5_steady_z": "{\\bf(d)} $Z = [5 - 5.175 (SS)]$",
    "fig5c_z": "at $\\phi=0.82,\\gamma = 0.082, Z = 2.928$",
    "alpha_random_baseline": "$\\alpha_{mean} = 41.4^{\\textdegree}$",
    "z_c_rigid": "$Z \\approx 2.89$ for rigid",
    "z_c_stressed": "$Z \\approx 3.0$ for rigid+stress percolatio",
    "mean_z_c_stressed_one": "$ \\langle Z_c \\rangle = 2.858$",
    "cluster_exponent": "represents a slope of $-1.75$, shown for reference",
    "rigid_before_jamming": "rigidity percolation precedes shear jamming in strain at any given density",
    "stressed_one_after_rigid": "the rigid+stress percolation along one direction occurs after the rigid percolation",
    "buckling": "$\\theta_b > 1 - 2 \\gamma_g$",
    "dem_at_d_plus_1": "It is clear that for finite friction too, jamming strain values correspond to $Z=4 (= D+1)$",
    "dem_bcm_2d": "The shear jamming strain values obtained from BCM and DEM methods are close to each other",
    "dem_bcm_3d": "the jamming strain values differ for BCM and DEM",
}

# The densities a claim is stated for: the paper's claims about shear jamming hold above
# its lower density limit (3D: "above the density phi = 0.55"; 2D: phi >= phi_RLP = 0.79 at
# mu = inf, phi >= 0.81 at mu = 1).  A row at a density outside is no test of the claim.
def in_claim_range(dim, mu, phi):
    if dim == 3:
        return phi > PAPER["lower_limit_3d_inf"][0] + 1e-9
    limit = PAPER["lower_limit_2d_inf" if mu == "inf" else "lower_limit_2d_1"][0]
    return phi >= limit - 1e-9
