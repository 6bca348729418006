

def test_the_no_jam_samples_follow_the_grip(mixed):
    """The no-jam cone generators (gripper frame) at each end and the centre of the grip range: ``T^T`` times the
    part frame's (the fixture groups do not move them)."""
    from admsel.conditions import nojam_samples

    part = nojam_samples(tolerances.at(mixed, ((0.0, 0.0),) * 3), 3)
    boxed = nojam_samples(mixed, 3)
    assert len(boxed) == 3 * len(part)
    for k, dy in enumerate((-0.01, 0.0, 0.01)):
        t = grip.twist_map((0.0, dy))
        for (lab, g), (lab0, g0) in zip(boxed[k * len(part):(k + 1) * len(part)], part):
            assert lab == f"{lab0},o=(0,{dy:.6g})"
            assert np.allclose(np.einsum("ij,gip->gjp", t, g0), g, rtol=1e-9, atol=1e-12)
