#!/usr/bin/env python3
"""MuJoCo's side of `taskman bench sim --scene grasp3`: the same hand holding the same box.

The hand is built in MJCF from our own URDF (assets/dlr_hit_hand/dlr_hit_hand.urdf): the same
bodies, joint origins and axes, limits, masses and inertias, capsule and box collisions, the
DIP joints coupled 1:1 to the PIP joints (joint equalities), the hand's own weight compensated
(`gravcomp`), hand colliders that touch only the object. Each DoF is held as TaskMan's
impedance holds it: a position actuator of the command's stiffness whose force is limited to
the command's torque limit, and the command's damping as joint damping. The box, its mass and
its pose in the palm, each joint's position and command come from the hold that `taskman bench
sim --scene grasp3 --json` ends in (its `hold` field), so both simulators time the same grasp.

Timing: `mj_step` at dt 1 ms on one thread, after 0.2 s of settling; wall time and this
thread's CPU time. MuJoCo's default contact settings let the box creep out of this grasp, so
`--mj-options` defaults to the cheapest measured settings that hold it (an elliptic cone,
impratio 10, one noslip iteration). Slip: the box's motion over the last 4 s (or the whole hold if shorter).

    python3 -m venv /tmp/mj && /tmp/mj/bin/pip install mujoco==4.1.0
    /tmp/mj/bin/python bench/mujoco/grasp3.py --taskman target/release/taskman --rounds 5

With `--taskman`, each round runs `taskman bench sim --scene grasp3 --json` and then MuJoCo on
the hold it reported, so both are timed side by side; it prints each side's best and median
steps/s and their ratio. Without it, `--hold FILE` (a saved `--json` report) gives the hold.
"""

import argparse
import json
import math
import statistics
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DEFAULT_URDF = REPO / "assets" / "dlr_hit_hand" / "dlr_hit_hand.urdf"
SETTLE_S = 0.2
# MuJoCo's defaults let the box creep out (16 mm over 4 s); the cheapest settings measured that
# hold it as TaskMan does (slip <= 0.05 mm over 4 s): see docs/performance.md.
HOLD_OPTIONS = 'cone="elliptic" impratio="10" noslip_iterations="1"'
SLIP_WINDOW_S = 4.0
DROP_M = 0.01


def floats(text, default):
    return [float(v) for v in text.split()] if text else list(default)


def rpy_to_quat(r, p, y):
    """URDF fixed-axis roll-pitch-yaw to a MuJoCo quaternion (w, x, y, z)."""
    cr, sr = math.cos(r / 2), math.sin(r / 2)
    cp, sp = math.cos(p / 2), math.sin(p / 2)
    cy, sy = math.cos(y / 2), math.sin(y / 2)
    return [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]


def origin_attrs(el):
    o = el.find("origin") if el is not None else None
    xyz = floats(o.get("xyz") if o is not None else None, [0, 0, 0])
    rpy = floats(o.get("rpy") if o is not None else None, [0, 0, 0])
    return xyz, rpy_to_quat(*rpy)


def fmt(v):
    return " ".join(f"{x:.9g}" for x in v)


def geom_xml(col, name):
    xyz, quat = origin_attrs(col)
    g = col.find("geometry")
    shape = list(g)[0]
    tag = shape.tag
    if tag == "box":
        size = [s / 2 for s in floats(shape.get("size"), [0, 0, 0])]
        body = f'type="box" size="{fmt(size)}"'
    elif tag == "capsule":  # urdf-rs extension: `length` is the cylinder between the caps
        body = f'type="capsule" size="{shape.get("radius")} {float(shape.get("length")) / 2:.9g}"'
    elif tag == "cylinder":
        body = f'type="cylinder" size="{shape.get("radius")} {float(shape.get("length")) / 2:.9g}"'
    elif tag == "sphere":
        body = f'type="sphere" size="{shape.get("radius")}"'
    else:
        raise SystemExit(f"{name}: collision geometry <{tag}> is not supported by this script")
    return (
        f'<geom name="{name}" {body} pos="{fmt(xyz)}" quat="{fmt(quat)}" '
        f'contype="1" conaffinity="0" friction="1 0.005 0.0001"/>'
    )


def hand_mjcf(urdf_path, hold, options=""):
    """The MJCF of the URDF hand with its DoF held as `hold` commands, and the box of `hold`."""
    robot = ET.parse(urdf_path).getroot()
    links = {l.get("name"): l for l in robot.findall("link")}
    joints = robot.findall("joint")
    children = {}
    parent_of = {}
    for j in joints:
        p, c = j.find("parent").get("link"), j.find("child").get("link")
        children.setdefault(p, []).append(j)
        parent_of[c] = p
    root = next(n for n in links if n not in parent_of)
    commands = {j["name"]: j for j in hold["joints"]}
    mimics = []

    def inertial(link):
        i = link.find("inertial")
        if i is None:
            return '<inertial pos="0 0 0" mass="0.001" diaginertia="1e-8 1e-8 1e-8"/>'
        xyz, quat = origin_attrs(i)
        if max(abs(q) for q in quat[1:]) > 1e-9:
            raise SystemExit(f"{link.get('name')}: a rotated inertial frame is not supported by this script")
        m = float(i.find("mass").get("value"))
        t = i.find("inertia")
        full = [float(t.get(k)) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
        return f'<inertial pos="{fmt(xyz)}" mass="{m}" fullinertia="{fmt(full)}"/>'

    def body(link_name, depth):
        link = links[link_name]
        out = [inertial(link)]
        for k, col in enumerate(link.findall("collision")):
            out.append(geom_xml(col, f"{link_name}_c{k}"))
        for j in children.get(link_name, []):
            child = j.find("child").get("link")
            xyz, quat = origin_attrs(j)
            inner = []
            kind = j.get("type")
            if kind in ("revolute", "continuous", "prismatic"):
                name = j.get("name")
                axis = floats(j.find("axis").get("xyz") if j.find("axis") is not None else None, [1, 0, 0])
                lim = j.find("limit")
                rng = ""
                if kind != "continuous" and lim is not None:
                    rng = f' range="{lim.get("lower")} {lim.get("upper")}"'
                mimic = j.find("mimic")
                cmd = commands.get(name)
                damping = cmd["command"]["damping"] if cmd else 0.01
                jtype = "slide" if kind == "prismatic" else "hinge"
                inner.append(
                    f'<joint name="{name}" type="{jtype}" axis="{fmt(axis)}"{rng} '
                    f'limited="{"true" if rng else "false"}" damping="{damping}" armature="2e-5"/>'
                )
                if mimic is not None:
                    mimics.append(
                        (name, mimic.get("joint"), float(mimic.get("multiplier", 1)), float(mimic.get("offset", 0)))
                    )
            out.append(
                f'<body name="{child}" pos="{fmt(xyz)}" quat="{fmt(quat)}" gravcomp="1">'
                + "".join(inner)
                + body(child, depth + 1)
                + "</body>"
            )
        return "".join(out)

    hand = body(root, 0)
    half = hold.get("object_half_extents") or [0.025, 0.025, 0.025]
    pos = hold["object_position"]
    x, y, z, w = hold["object_rotation"]
    equalities = "".join(
        f'<joint joint1="{f}" joint2="{l}" polycoef="{o} {m} 0 0 0"/>' for f, l, m, o in mimics
    )
    actuators = "".join(
        f'<position name="a_{j["name"]}" joint="{j["name"]}" kp="{j["command"]["stiffness"]}" '
        f'forcelimited="true" forcerange="{-j["command"]["max_effort"]} {j["command"]["max_effort"]}"/>'
        for j in hold["joints"]
    )
    return f"""<mujoco model="{robot.get('name')}_grasp">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" {options}/>
  <worldbody>
    <body name="{root}">{hand}</body>
    <body name="box" pos="{fmt(pos)}" quat="{fmt([w, x, y, z])}">
      <freejoint/>
      <geom name="box" type="box" size="{fmt(half)}" mass="{hold.get('object_mass', 0.1)}"
            contype="1" conaffinity="1" friction="1 0.005 0.0001"/>
    </body>
  </worldbody>
  <equality>{equalities}</equality>
  <actuator>{actuators}</actuator>
</mujoco>"""


def run_mujoco(urdf, hold, seconds, dt, gravity, options=""):
    import mujoco
    import numpy as np

    model = mujoco.MjModel.from_xml_string(hand_mjcf(urdf, hold, options))
    model.opt.timestep = dt
    model.opt.gravity[:] = [0, -9.81, 0] if gravity == "sideways" else [0, 0, -9.81]
    data = mujoco.MjData(model)
    for j in hold["joints"]:
        data.qpos[model.joint(j["name"]).qposadr[0]] = j["position"]
        data.ctrl[model.actuator("a_" + j["name"]).id] = j["command"]["target"]
    for e in range(model.neq):  # followers start where their coupling puts them
        j1, j2 = model.eq_obj1id[e], model.eq_obj2id[e]
        c = model.eq_data[e]
        data.qpos[model.jnt_qposadr[j1]] = c[0] + c[1] * data.qpos[model.jnt_qposadr[j2]]
    mujoco.mj_forward(model, data)
    box = model.body("box").id
    for _ in range(int(round(SETTLE_S / dt))):
        mujoco.mj_step(model, data)
    n = int(round(seconds / dt))
    window = int(round(min(seconds, SLIP_WINDOW_S) / dt))
    start = data.xpos[box].copy()
    c0, t0 = time.thread_time(), time.perf_counter()
    for _ in range(n - window):
        mujoco.mj_step(model, data)
    before = data.xpos[box].copy()
    for _ in range(window):
        mujoco.mj_step(model, data)
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    after = data.xpos[box]
    return {
        "mujoco": mujoco.__version__,
        "steps": n,
        "steps_per_s": n / wall,
        "steps_per_cpu_s": n / cpu if cpu > 0 else None,
        "slip_mm": float(np.linalg.norm(after - before)) * 1e3,
        "object_dropped": bool(np.linalg.norm(after - start) > DROP_M),
        "contacts": int(data.ncon),
        "nv": int(model.nv),
    }


def run_taskman(exe, args):
    cmd = [exe, "bench", "sim", "--scene", "grasp3", "--json", "--seconds", str(args.seconds),
           "--dt", str(args.dt), "--mode", args.mode, "--gravity", args.gravity]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def summary(label, runs, key):
    vals = [r[key] for r in runs if r.get(key)]
    if not vals:
        return None
    return {"best": max(vals), "median": statistics.median(vals)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--urdf", default=str(DEFAULT_URDF), help="the hand (default: the built-in DLR/HIT Hand II)")
    ap.add_argument("--taskman", help="the taskman binary: run its grasp3 bench each round, MuJoCo on its hold")
    ap.add_argument("--hold", help="a saved `taskman bench sim --scene grasp3 --json` report (without --taskman)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--dt", type=float, default=0.001)
    ap.add_argument("--mode", default="3", help="the grasp (2, 3 or 5 fingers), passed to taskman")
    ap.add_argument("--gravity", default="down", choices=["down", "sideways"])
    ap.add_argument("--mj-options", default=HOLD_OPTIONS,
                    help=f"attributes of MJCF's <option> (default: {HOLD_OPTIONS}; '' for MuJoCo's defaults)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args()
    if not args.taskman and not args.hold:
        ap.error("give --taskman (run both side by side) or --hold (a saved taskman report)")
    saved = json.loads(Path(args.hold).read_text()) if args.hold else None
    ours, theirs = [], []
    for k in range(args.rounds):
        report = run_taskman(args.taskman, args) if args.taskman else saved
        if report.get("hold") is None:
            raise SystemExit("the taskman report has no hold (is it a grasp3 report?)")
        if args.taskman:
            ours.append(report)
        mj = run_mujoco(args.urdf, report["hold"], args.seconds, args.dt, args.gravity, args.mj_options)
        theirs.append(mj)
        if not args.json:
            line = f"round {k + 1}: MuJoCo {mj['mujoco']} {mj['steps_per_s']:.0f} steps/s " \
                   f"({mj['steps_per_cpu_s']:.0f} per CPU s), slip {mj['slip_mm']:.4f} mm, " \
                   f"{'dropped' if mj['object_dropped'] else 'held'}, {mj['contacts']} contacts"
            if args.taskman:
                line += f"; taskman {report['steps_per_s']:.0f} steps/s " \
                        f"({report['steps_per_cpu_s']:.0f} per CPU s), slip {report['slip_mm']:.4f} mm, " \
                        f"{'dropped' if report['object_dropped'] else 'held'}"
            print(line, flush=True)
    out = {"rounds": args.rounds, "mujoco": {}, "taskman": {}, "ratio": {}}
    for key in ("steps_per_s", "steps_per_cpu_s"):
        m = summary("mujoco", theirs, key)
        out["mujoco"][key] = m
        if ours:
            t = summary("taskman", ours, key)
            out["taskman"][key] = t
            if m and t:
                out["ratio"][key] = {s: t[s] / m[s] for s in ("best", "median")}
    if args.json:
        print(json.dumps(out, indent=2))
        return
    for key, what in (("steps_per_s", "wall"), ("steps_per_cpu_s", "CPU")):
        m = out["mujoco"][key]
        if not m:
            continue
        text = f"{what}: MuJoCo best {m['best']:.0f}, median {m['median']:.0f} steps/s"
        r = out["ratio"].get(key)
        if r:
            t = out["taskman"][key]
            text += f"; taskman best {t['best']:.0f}, median {t['median']:.0f}" \
                    f"; taskman/MuJoCo {r['best']:.2f}x best, {r['median']:.2f}x median"
        print(text)


if __name__ == "__main__":
    sys.exit(main())
