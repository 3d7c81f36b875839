import math

import numpy as np

from oscillators import CpgNetwork, chain


def test_adapter_equals_cpg_simulator(controllers):
    c = controllers["cpg"]
    p = c.parameters({"omega[m1]": 2.0, "R[m2]": 0.8, "X[m3]": 0.2, "w[m0-m1]": 3.0})
    u = c.simulate(p, 400).setpoints[0]
    net = CpgNetwork(chain(4, bias=math.pi / 3))
    q = net.parameters(
        omega=[math.pi / 2, 2.0, math.pi / 2, math.pi / 2],
        amplitude=[0.5, 0.5, 0.8, 0.5],
        offset=[0, 0, 0, 0.2],
    )
    q[3 * 4 + 2 : 3 * 4 + 4] = 3.0  # both directions of m0-m1
    traj = net.simulator(dt=0.01).run(net.initial_state(), q, 400)
    # set-point k is theta(x_k): the simulator's outputs 0..399
    np.testing.assert_allclose(u, traj.y[:400], atol=1e-12)


def test_default_biases_come_from_graph(controllers):
    c = controllers["cpg"]
    d = c.layout.to_dict(c.layout.defaults())
    assert d["varphi[m1-m2]"] == math.pi / 3 and d["w[m0-m1]"] == 5.0


def test_limit_cycle_phase_lags(controllers):
    c = controllers["cpg"]
    u = c.simulate(c.layout.defaults(), 3000).setpoints[0]
    # after convergence theta_i = R cos(omega t + phase_i): neighbours lag by the bias
    z = np.fft.rfft(u[-2000:], axis=0)
    k = np.argmax(np.abs(z[:, 0]))
    ph = np.angle(z[k])
    lag = np.mod(ph[0] - ph[1], 2 * np.pi)
    assert min(abs(lag - math.pi / 3), abs(lag - (2 * math.pi - math.pi / 3))) < 0.05
