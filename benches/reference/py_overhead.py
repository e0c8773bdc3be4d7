"""The Python package against Pinocchio from Python (see py_overhead.sh).

usage: python py_overhead.py ARM.aim [CALLS]

1. Builds modrob.Model from the AIM and a Pinocchio model from the same robot's
   URDF (Model.to_urdf, what `modrob urdf` writes), and checks that the pose of link
   v7 agrees at 20 seeded postures to 1e-9.
2. Per call, from Python, over 256 seeded postures cycled (the median over 7 rounds
   of the mean of CALLS calls, wall and process CPU time; each round times every
   method in turn, so that all see the same load): Model.fk(q) (every link's pose, a (7, 4, 4) array),
   Model.fk(q, link=7) (a (4, 4) array), pinocchio.forwardKinematics(model, data, q)
   (fills data.oMi, returns nothing).
3. Batch: Model.fk_many(Q) over 10^5 seeded postures against the Python loop
   [m.fk(q) for q in Q] (and the same with link=7), each also with out= (a buffer
   allocated once, reused every round): median of 5 interleaved rounds, wall and
   process CPU time (every thread of fk_many counted).
"""

import json
import math
import os
import sys
import time

import numpy as np
import pinocchio as pin

import modrob

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from kin_pinocchio import q_of  # noqa: E402  (one mapping of postures)


def main():
    aim = sys.argv[1]
    calls = int(sys.argv[2]) if len(sys.argv) > 2 else 200_000
    m = modrob.Model(modrob.Aim.from_file(aim))
    model = pin.buildModelFromXML(m.to_urdf("arm-6r"))
    data = model.createData()
    fid = model.getFrameId("v7")
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(20):
        a = rng.uniform(-math.pi, math.pi, 6)
        pin.forwardKinematics(model, data, q_of(model, a))
        pin.updateFramePlacements(model, data)
        worst = max(worst, float(np.abs(data.oMf[fid].homogeneous - m.fk(a, link=7)).max()))
    print(f"modrob.Model.fk vs Pinocchio at 20 postures: pose of v7 differs by {worst:.2e}")
    if worst > 1e-9:
        sys.exit("modrob and Pinocchio disagree")

    angles = [rng.uniform(-math.pi, math.pi, 6) for _ in range(256)]
    qs = [q_of(model, a) for a in angles]

    def pin_loop(n):
        for i in range(n):
            pin.forwardKinematics(model, data, qs[i & 255])

    def fk_loop(n):
        fk = m.fk
        for i in range(n):
            fk(angles[i & 255])

    def fk_link_loop(n):
        fk = m.fk
        for i in range(n):
            fk(angles[i & 255], 7)

    # Rounds interleave the methods, so that each sees the same share of a loaded
    # machine; per method the median over the rounds, of wall and of process CPU time.
    per_call = {"pin": pin_loop, "fk": fk_loop, "fk_link": fk_link_loop}
    walls = {k: [] for k in per_call}
    cpus = {k: [] for k in per_call}
    for _ in range(7):
        for k, f in per_call.items():
            w, c = time.perf_counter(), time.process_time()
            f(calls)
            walls[k].append((time.perf_counter() - w) * 1e9 / calls)
            cpus[k].append((time.process_time() - c) * 1e9 / calls)
    med = lambda xs: sorted(xs)[len(xs) // 2]  # noqa: E731
    t_pin, t_fk, t_fk1 = (med(walls[k]) for k in ("pin", "fk", "fk_link"))
    c_pin, c_fk, c_fk1 = (med(cpus[k]) for k in ("pin", "fk", "fk_link"))
    cpu = min(1.0, sum(map(sum, cpus.values())) / sum(map(sum, walls.values())))

    big = rng.uniform(-math.pi, math.pi, (100_000, 6))
    buf = np.empty((len(big), m.link_count, 4, 4))
    buf1 = np.empty((len(big), 4, 4))
    batch = {
        "many": lambda: m.fk_many(big),
        "many_out": lambda: m.fk_many(big, out=buf),
        "loop": lambda: [m.fk(q) for q in big],
        "many1": lambda: m.fk_many(big, link=7),
        "many1_out": lambda: m.fk_many(big, link=7, out=buf1),
        "loop1": lambda: [m.fk(q, link=7) for q in big],
    }
    secs = {k: [] for k in batch}
    csecs = {k: [] for k in batch}
    for _ in range(5):
        for k, f in batch.items():
            t, c = time.perf_counter(), time.process_time()
            f()
            secs[k].append(time.perf_counter() - t)
            csecs[k].append(time.process_time() - c)
    s_many, s_loop, s_many1, s_loop1 = (med(secs[k]) for k in ("many", "loop", "many1", "loop1"))
    s_out, s_out1 = med(secs["many_out"]), med(secs["many1_out"])
    c_out, c_out1 = med(csecs["many_out"]), med(csecs["many1_out"])
    # Process CPU time counts every thread of fk_many: the loop's CPU time over it is
    # the work saved, whatever the share of the cores the run had.
    c_many, c_loop, c_many1, c_loop1 = (med(csecs[k]) for k in ("many", "loop", "many1", "loop1"))
    # fk_many is fk row by row, to the bit (crates/modrob-kinematics/src/batch.rs).
    assert np.array_equal(m.fk_many(big[:3]), np.stack([m.fk(q) for q in big[:3]]))
    assert np.array_equal(m.fk_many(big[:9], link=7), np.stack([m.fk(q, link=7) for q in big[:9]]))
    assert np.array_equal(buf, m.fk_many(big)) and np.array_equal(buf1, m.fk_many(big, link=7))

    print()
    print(f"{'per call from Python (median of 7 rounds)':<48} {'wall ns':>8} {'cpu ns':>8}  time vs Pinocchio (wall, cpu)")
    print(f"{'pinocchio.forwardKinematics ' + pin.__version__:<48} {t_pin:>8.0f} {c_pin:>8.0f}")
    print(f"{'modrob.Model.fk(q): (7, 4, 4) array':<48} {t_fk:>8.0f} {c_fk:>8.0f}  {t_fk / t_pin:.2f}x, {c_fk / c_pin:.2f}x")
    print(f"{'modrob.Model.fk(q, link=7): (4, 4) array':<48} {t_fk1:>8.0f} {c_fk1:>8.0f}  {t_fk1 / t_pin:.2f}x, {c_fk1 / c_pin:.2f}x")
    print(f"(cpu share of wall time: {cpu:.2f})")
    print()
    print(f"{'10^5 postures (median of 5 rounds)':<48} {'wall s':>8} {'cpu s':>8}  loop / fk_many (wall, cpu)")
    print(f"{'Model.fk_many(Q)':<48} {s_many:>8.3f} {c_many:>8.3f}  {s_loop / s_many:.1f}x, {c_loop / c_many:.1f}x")
    print(f"{'Model.fk_many(Q, out=buf)':<48} {s_out:>8.3f} {c_out:>8.3f}  {s_loop / s_out:.1f}x, {c_loop / c_out:.1f}x")
    print(f"{'[m.fk(q) for q in Q]':<48} {s_loop:>8.3f} {c_loop:>8.3f}")
    print(f"{'Model.fk_many(Q, link=7)':<48} {s_many1:>8.3f} {c_many1:>8.3f}  {s_loop1 / s_many1:.1f}x, {c_loop1 / c_many1:.1f}x")
    print(f"{'Model.fk_many(Q, link=7, out=buf)':<48} {s_out1:>8.3f} {c_out1:>8.3f}  {s_loop1 / s_out1:.1f}x, {c_loop1 / c_out1:.1f}x")
    print(f"{'[m.fk(q, link=7) for q in Q]':<48} {s_loop1:>8.3f} {c_loop1:>8.3f}")
    if os.environ.get("BENCH_JSON"):
        with open(os.environ["BENCH_JSON"], "w") as f:
            json.dump({
                "pinocchio_version": pin.__version__,
                "ns_per_call": {"pinocchio_fk": t_pin, "modrob_fk": t_fk, "modrob_fk_link": t_fk1},
                "cpu_ns_per_call": {"pinocchio_fk": c_pin, "modrob_fk": c_fk, "modrob_fk_link": c_fk1},
                "cpu_fraction": cpu,
                "postures": len(big),
                "seconds_1e5": {"fk_many": s_many, "fk_loop": s_loop,
                                "fk_many_link": s_many1, "fk_loop_link": s_loop1,
                                "fk_many_out": s_out, "fk_many_link_out": s_out1},
                "cpu_seconds_1e5": {"fk_many": c_many, "fk_loop": c_loop,
                                    "fk_many_link": c_many1, "fk_loop_link": c_loop1,
                                    "fk_many_out": c_out, "fk_many_link_out": c_out1},
            }, f)


if __name__ == "__main__":
    main()
