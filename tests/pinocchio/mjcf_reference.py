#!/usr/bin/env python3
"""Reference dynamics of MJCF models from Pinocchio (`buildModelFromMJCF`) for dynctl's tests.

Usage:
    mjcf_reference.py FILE SEED COUNT [VARIANT]

FILE is a path, or `gym:NAME` for the file NAME of PyPI's gymnasium under
`gymnasium/envs/mujoco/assets/`. VARIANT makes Pinocchio's reading and MuJoCo's (dynctl's)
agree where Pinocchio 4.1 departs from MuJoCo, by rewriting the file both then read:
    collide   every geom gets contype="1": Pinocchio gives mass only to geoms that collide
              (not contype = conaffinity = 0), MuJoCo to every geom in inertiagrouprange
    unscaled  <compiler settotalmass> removed: Pinocchio ignores it, MuJoCo scales the masses

Prints one JSON object on stdout:
    file          absolute path of FILE
    xml           the text Pinocchio loaded (FILE's, or the variant's)
    joints        Pinocchio's joints in order, each {name, kind (shortname), nq, nv}; a body's
                  several MJCF joints are one `Composite_{first}` joint
    gravity       the file's `<option gravity>` (world frame), which Pinocchio 4.1 does not read:
                  the script sets it on Pinocchio's model
    states        COUNT objects, each with
        q         Pinocchio's configuration: a free flyer's position uniform in [-1, 1]^3 and
                  orientation uniform (x y z w), every other coordinate uniform in [-pi, pi]
        base      the free flyer's joint placement in the world, oMi[1] as x y z qx qy qz qw
                  (MuJoCo's qpos of the free joint), null without one
        v, a, tau standard normal (numpy's default_rng(SEED))
        mass_matrix  crba, symmetrised (nv x nv, row-major; armature included)
        rnea      rnea(q, v, a) (armature included)
        aba       aba(q, v, tau)
        frames    {name: {translation, rotation (row-major)}} of every BODY and OP_FRAME (site)
                  frame, in the world
Only the first body of <worldbody> is read by Pinocchio 4.1; the test compares the joints and
frames both models have.
"""

import importlib.metadata
import json
import math
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin


def resolve(name):
    if name.startswith("gym:"):
        for f in importlib.metadata.files("gymnasium"):
            if str(f).endswith("mujoco/assets/" + name[4:]):
                return Path(f.locate()).resolve()
        raise SystemExit(f"gymnasium has no {name[4:]}")
    return Path(name).resolve()


def variant(text, kind):
    root = ET.fromstring(text)
    if kind == "collide":
        for g in root.iter("geom"):
            g.set("contype", "1")
    elif kind == "unscaled":
        for c in root.iter("compiler"):
            c.attrib.pop("settotalmass", None)
    else:
        raise SystemExit(f"unknown variant {kind}")
    return ET.tostring(root, encoding="unicode")


def option_gravity(text):
    """The `<option gravity>` of the file (MuJoCo's default without one)."""
    g = [0.0, 0.0, -9.81]
    for o in ET.fromstring(text).iter("option"):
        if "gravity" in o.attrib:
            g = [float(x) for x in o.get("gravity").split()]
    return np.array(g)


def random_q(model, rng):
    q = []
    for j in model.joints[1:]:
        if j.shortname() == "JointModelFreeFlyer":
            quat = rng.standard_normal(4)
            q += list(rng.uniform(-1, 1, 3)) + list(quat / np.linalg.norm(quat))
        elif j.nq == j.nv:
            q += list(rng.uniform(-math.pi, math.pi, j.nq))
        else:
            raise SystemExit(f"joint {j.shortname()} with nq != nv is not handled")
    return np.array(q)


def main():
    path = resolve(sys.argv[1])
    seed, count = int(sys.argv[2]), int(sys.argv[3])
    text = path.read_text()
    if len(sys.argv) > 4:
        text = variant(text, sys.argv[4])
    if len(sys.argv) > 4:
        with tempfile.TemporaryDirectory() as tmp:
            rewritten = Path(tmp) / path.name
            rewritten.write_text(text)
            model = pin.buildModelFromMJCF(str(rewritten))
    else:
        model = pin.buildModelFromMJCF(str(path))
    model.gravity.linear = option_gravity(text)
    data = model.createData()
    rng = np.random.default_rng(seed)
    free = model.joints[1].shortname() == "JointModelFreeFlyer"
    frames = [f for f in model.frames if f.type in (pin.FrameType.BODY, pin.FrameType.OP_FRAME)]
    states = []
    for _ in range(count):
        q = random_q(model, rng)
        v, a, tau = (rng.standard_normal(model.nv) for _ in range(3))
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        rnea = pin.rnea(model, data, q, v, a)
        aba = pin.aba(model, data, q, v, tau)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        base = list(pin.SE3ToXYZQUAT(data.oMi[1])) if free else None
        placed = {
            f.name: {
                "translation": list(data.oMf[k].translation),
                "rotation": data.oMf[k].rotation.tolist(),
            }
            for k, f in enumerate(model.frames)
            if f in frames
        }
        states.append(
            {
                "q": list(q),
                "base": base,
                "v": list(v),
                "a": list(a),
                "tau": list(tau),
                "mass_matrix": m.tolist(),
                "rnea": list(rnea),
                "aba": list(aba),
                "frames": placed,
            }
        )
    json.dump(
        {
            "file": str(path),
            "xml": text,
            "joints": [
                {"name": model.names[i], "kind": model.joints[i].shortname(), "nq": model.joints[i].nq, "nv": model.joints[i].nv}
                for i in range(1, model.njoints)
            ],
            "gravity": list(model.gravity.linear),
            "states": states,
        },
        sys.stdout,
    )


if __name__ == "__main__":
    main()
