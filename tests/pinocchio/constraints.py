#!/usr/bin/env python3
"""Reference constrained dynamics from Pinocchio for dynctl's conformance tests.

Usage:
    constraints.py SPEC

SPEC is one JSON object:
    urdf         a path, or `erd:REL` (see reference.py)
    floating     true to load the URDF on a free flyer (`JointModelFreeFlyer`)
    seed, count  the random states (numpy's default_rng(seed)): q as in reference.py (the
                 base position uniform in [-1, 1]^3 and a uniform orientation when floating,
                 each joint uniform within its limits or [-pi, pi]), v and tau standard normal
    constraints  a list of objects, each
        type        "3D" | "6D" (CONTACT_3D, CONTACT_6D)
        reference   "LOCAL" | "LOCAL_WORLD_ALIGNED"
        frame1      a frame name; its parent joint and placement give joint1 and
                    joint1_placement, composed with `placement1`
        frame2      a frame name for a loop closure, or null for the world
        placement1, placement2
                    [x, y, z, roll, pitch, yaw]: the contact frame in frame1 (frame2), or for
                    the world (frame2 null) the anchor in the world (joint2_placement)
        kp, kd      Baumgarte gains (the same on every axis)
    mu, max_iter, accuracy   the ProximalSettings(accuracy, mu, max_iter)
    restitution  the impulse's restitution coefficient, or null to skip impulseDynamics

Prints one JSON object: joint_names (Pinocchio's order, the free flyer left out) and states,
COUNT objects with q, v, tau, ddq (`constraintDynamics`), lambda (`data.lambda_c`),
derivatives (`computeConstraintDynamicsDerivatives` after it: ddq_dq, ddq_dv, ddq_dtau,
dlambda_dq, dlambda_dv, dlambda_dtau, each a list of rows, columns in Pinocchio's v order), and
v_after (`impulseDynamics`'s `dq_after`) and impulse (`data.impulse_c`) unless skipped.
Vectors have one entry per joint after the free flyer's 7 (q) or 6 (v) entries.
"""

import json
import os
import sys

import numpy as np
import pinocchio as pin

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reference import fail, joint_angles, one_dof_joints, resolve  # noqa: E402


# The names of `computeConstraintDynamicsDerivatives`' results, in its tuple's order.
DERIVATIVES = ["ddq_dq", "ddq_dv", "ddq_dtau", "dlambda_dq", "dlambda_dv", "dlambda_dtau"]


def placement(values):
    """The SE3 of [x, y, z, roll, pitch, yaw]."""
    return pin.SE3(pin.rpy.rpyToMatrix(*values[3:]), np.array(values[:3]))


def constraint_models(model, path, specs):
    """Pinocchio's RigidConstraintModels of `specs`."""
    kinds = {"3D": pin.ContactType.CONTACT_3D, "6D": pin.ContactType.CONTACT_6D}
    frames = {"LOCAL": pin.LOCAL, "LOCAL_WORLD_ALIGNED": pin.LOCAL_WORLD_ALIGNED}
    models = []
    for s in specs:
        for name in [s["frame1"], s["frame2"]]:
            if name is not None and not model.existFrame(name):
                fail(f"{path}: no frame `{name}`")
        f1 = model.frames[model.getFrameId(s["frame1"])]
        joint1, place1 = f1.parentJoint, f1.placement * placement(s["placement1"])
        if s["frame2"] is None:
            joint2, place2 = 0, placement(s["placement2"])
        else:
            f2 = model.frames[model.getFrameId(s["frame2"])]
            joint2, place2 = f2.parentJoint, f2.placement * placement(s["placement2"])
        kind, ref = kinds[s["type"]], frames[s["reference"]]
        c = pin.RigidConstraintModel(kind, model, joint1, place1, joint2, place2, ref)
        gains = c.m_baumgarte_parameters
        gains.Kp, gains.Kd = s["kp"], s["kd"]
        c.setBaumgarteCorrectorParameters(gains)
        if (c.m_baumgarte_parameters.Kp, c.m_baumgarte_parameters.Kd) != (s["kp"], s["kd"]):
            fail("the Baumgarte gains were not set")
        models.append(c)
    return pin.StdVec_RigidConstraintModel(models)


def main(spec):
    path = resolve(spec["urdf"])
    floating = spec["floating"]
    if floating:
        model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    else:
        model = pin.buildModelFromUrdf(path)
    data = model.createData()
    first = 2 if floating else 1
    names, kinds = one_dof_joints(model, path, first)
    if any(k == "continuous" for k in kinds):
        fail(f"{path}: continuous joints are not supported here")
    cms = constraint_models(model, path, spec["constraints"])
    cds = pin.StdVec_RigidConstraintData([c.createData() for c in cms])
    settings = pin.ProximalSettings(spec["accuracy"], spec["mu"], spec["max_iter"])
    rng = np.random.default_rng(spec["seed"])
    states = []
    for _ in range(spec["count"]):
        q = pin.neutral(model)
        if floating:
            q[:3] = rng.uniform(-1.0, 1.0, 3)
            quat = rng.standard_normal(4)
            q[3:7] = quat / np.linalg.norm(quat)
        joint_angles(model, kinds, q, rng, first)
        v, tau = rng.standard_normal(model.nv), rng.standard_normal(model.nv)
        pin.initConstraintDynamics(model, data, cms, cds)
        ddq = pin.constraintDynamics(model, data, q, v, tau, cms, cds, settings).copy()
        derivatives = pin.computeConstraintDynamicsDerivatives(model, data, cms, cds, settings)
        state = {
            "derivatives": dict(zip(DERIVATIVES, (np.array(d).tolist() for d in derivatives))),
            "q": q.tolist(),
            "v": v.tolist(),
            "tau": tau.tolist(),
            "ddq": ddq.tolist(),
            "lambda": data.lambda_c.tolist(),
        }
        if spec["restitution"] is not None:
            pin.initConstraintDynamics(model, data, cms, cds)
            impulse = pin.ProximalSettings(spec["accuracy"], spec["mu"], 1)
            v_after = pin.impulseDynamics(
                model, data, q, v, cms, cds, spec["restitution"], impulse
            )
            state["v_after"] = v_after.tolist()
            state["impulse"] = data.impulse_c.tolist()
        states.append(state)
    json.dump({"joint_names": names, "states": states}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        fail("usage: constraints.py SPEC")
    main(json.loads(sys.argv[1]))
