import vertex
net = vertex.Network.hexagonal(6, 6)  # 36 regular hexagons at the Table I ground state
p = vertex.Protocol(net, delta_lambda=0.06, seed=1, box=("pure_shear", 0.1))
p.advance(1.0)  # 100 steps of dt = 0.01 tau (OU tensions, force balance, T1s): one C call
print(f"t = {p.time:.2f} tau, W/N = {net.energy() / net.cell_count:.6f}, T1s = {p.counts.t1}")
