#!/usr/bin/env python3
"""Pinocchio's free-flyer configuration space, for dynctl's `free_flyer` conformance test.

Usage: free_flyer.py SEED COUNT

Prints one JSON list of COUNT objects, each with
    q0, q2   random configurations (pin.randomConfiguration of a free-flyer model:
             position in [-2, 2]^3, quaternion x y z w)
    v        a standard normal velocity (6: linear, angular, base frame)
    q1       pin.integrate(model, q0, v)
    d        pin.difference(model, q0, q2)
"""

import json
import sys

import numpy as np
import pinocchio as pin


def main(argv):
    seed, count = int(argv[1]), int(argv[2])
    model = pin.Model()
    model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    lower = np.concatenate([-2.0 * np.ones(3), -np.ones(4)])
    upper = np.concatenate([2.0 * np.ones(3), np.ones(4)])
    np.random.seed(seed)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        q0 = pin.randomConfiguration(model, lower, upper)
        q2 = pin.randomConfiguration(model, lower, upper)
        v = rng.standard_normal(6)
        out.append(
            {
                "q0": q0.tolist(),
                "q2": q2.tolist(),
                "v": v.tolist(),
                "q1": pin.integrate(model, q0, v).tolist(),
                "d": pin.difference(model, q0, q2).tolist(),
            }
        )
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(sys.argv)
