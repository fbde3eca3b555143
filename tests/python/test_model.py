import numpy as np
import pytest

from bogie import DOF_NAMES, PAPER_GAINS, BogieParameters, LinearModel


@pytest.fixture
def model():
    return LinearModel(BogieParameters().with_yaw_damper_fault(), speed_kmh=350.0)


def test_shapes_and_names(model):
    assert model.M.shape == (8, 8) and model.E.shape == (8, 2) and model.w.shape == (8,)
    assert model.A.shape == (16, 16) and model.B.shape == (16, 2) and model.F.shape == (16,)
    assert model.dof_names == DOF_NAMES
    assert model.state_names[8] == "dy_w1/dt"
    passive = LinearModel(speed_kmh=100.0, configuration="passive")
    assert passive.A.shape == (12, 12) and passive.dof_names == DOF_NAMES[:6]


def test_suspension_symmetric_and_wheel_rail_not(model):
    assert np.allclose(model.K_b, model.K_b.T, rtol=0, atol=1e-9)
    assert np.allclose(model.C_b, model.C_b.T, rtol=0, atol=1e-9)
    assert np.allclose(model.C, model.C.T)  # the paper: C = C_b + C_r is symmetric
    assert not np.allclose(model.K_r, model.K_r.T)  # creep coupling of lateral and yaw


def test_state_space_is_eq_4_5(model):
    Minv = np.linalg.inv(model.M)
    A = np.block([[np.zeros((8, 8)), np.eye(8)], [-Minv @ model.K, -Minv @ model.C]])
    assert np.allclose(model.A, A, rtol=1e-12, atol=1e-9)
    assert np.allclose(model.B[8:], Minv @ model.E) and not model.B[:8].any()
    assert np.allclose(model.F[8:], Minv @ model.w)
    assert np.allclose(model.w, [model.params.primary_lateral_stiffness, 0] * 2 + [0] * 4)


def test_subsystem_blocks_follow_eq_7(model):
    blocks = model.subsystem()
    T = model.T
    assert np.allclose(T @ T.T, np.eye(16))
    assert not (T @ model.B)[8:].any()  # B_N = [B_N1; 0]
    assert not (T @ model.F)[:8].any()  # F_N = [0; F_N2]
    assert blocks["A_N11"].shape == (8, 8) and blocks["B_N1"].shape == (8, 2)
    # (A_N11, B_N1) is controllable (section 2.2): the Popov-Belevitch-Hautus test, rank
    # [lambda I - A, B] = 8 at every eigenvalue (better conditioned than the Kalman matrix).
    # B is scaled to A's size first (1/m_f is 1e-8 of |A|); an uncontrollable mode gives 1e-16.
    A, B = blocks["A_N11"], blocks["B_N1"]
    B = B * (np.linalg.norm(A) / np.linalg.norm(B))
    for lam in np.linalg.eigvals(A):
        pbh = np.hstack([lam * np.eye(8) - A, B])
        singular = np.linalg.svd(pbh, compute_uv=False)
        assert singular[-1] > 1e-6 * singular[0]


def test_closed_loop_in_both_orders_has_one_spectrum(model):
    gains = (2000.0, 30000.0, -1500.0, 45000.0)
    original, reordered = model.closed_loop(gains), model.closed_loop(gains, reordered=True)
    assert np.allclose(model.T @ original @ model.T.T, reordered)
    # Eq. 10 by hand: A_N - B_N [K_c D, 0]
    Kc = np.array([[gains[0], 0, gains[1], 0], [0, gains[2], 0, gains[3]]])
    AN, BN = model.T @ model.A @ model.T.T, model.T @ model.B
    by_hand = AN - BN @ np.hstack([Kc @ model.D, np.zeros((2, 8))])
    assert np.allclose(reordered, by_hand)
    assert np.allclose(model.closed_loop((0, 0, 0, 0)), model.A)


def test_passive_model_refuses_feedback():
    passive = LinearModel(configuration="passive")
    with pytest.raises(ValueError, match="passive"):
        passive.closed_loop(PAPER_GAINS)
    with pytest.raises(ValueError, match="passive"):
        passive.T
    with pytest.raises(ValueError, match="configuration must be one of"):
        LinearModel(configuration="active")
    with pytest.raises(ValueError, match="speed"):
        LinearModel(speed_kmh=0.0)
    with pytest.raises(ValueError, match=r"shape \(4,\) or \(n, 4\)"):
        LinearModel().closed_loop((1.0, 2.0))


def test_python_control_state_spaces(model):
    control = pytest.importorskip("control")
    open_loop = model.to_control()
    assert isinstance(open_loop, control.StateSpace)
    assert open_loop.input_labels == ["u1", "u2", "d"]
    assert open_loop.output_labels == ["z_rel_o1", "z_rel_o2", "v_o1", "v_o2"]
    assert open_loop.state_labels == list(model.state_names)
    closed = model.to_control(PAPER_GAINS)
    assert closed.input_labels == ["d"] and closed.output_labels[-2:] == ["u1", "u2"]
    expected = np.sort_complex(np.linalg.eigvals(model.closed_loop(PAPER_GAINS)))
    assert np.allclose(np.sort_complex(closed.poles()), expected, rtol=1e-8)
    # The control outputs are u = -K_c z: a static check on one state vector
    x = np.linspace(-1, 1, 16)
    Kc = np.array([[1858.0, 0, 40630.0, 0], [0, 1858.0, 0, 40630.0]])
    assert np.allclose(closed.C[-2:] @ x, -Kc @ (open_loop.C @ x))
    passive = LinearModel(configuration="passive").to_control()
    assert passive.output_labels == list(DOF_NAMES[:6])


def test_the_control_force_matrix_closes_the_loop():
    # u = -K_c D T_1 x fed through B is the closed loop of Eq. 10 (its own C++ assembly).
    model = LinearModel(BogieParameters().with_yaw_damper_fault(), 350.0)
    G = model.control_force_matrix(PAPER_GAINS)
    assert G.shape == (2, 16)
    closed = model.closed_loop(PAPER_GAINS)
    assert np.allclose(model.A + model.B @ G, closed, rtol=0, atol=1e-12 * np.abs(closed).max())
