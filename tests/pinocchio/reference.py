#!/usr/bin/env python3
"""Reference dynamics from Pinocchio for dynctl's conformance tests.

Usage:
    reference.py URDF TIP SEED COUNT [FRAMES]
    reference.py --floating URDF SEED COUNT FRAMES
    reference.py --resolve URDF
    reference.py --joint-names URDF...

URDF is a path, or `erd:REL` for a file of PyPI's example-robot-data, REL being the path under
its `robots/` folder (e.g. `erd:ur_description/urdf/ur5_robot.urdf`). TIP is the name of a link
(or any frame) of the URDF; FRAMES, when given, a comma-separated list of frames. `--resolve`
only prints the absolute path of URDF. `--joint-names` prints, for each URDF, an object with
`urdf` (the absolute path) and `joint_names` (Pinocchio's `model.names[1:]`: its joints in its
order), as one JSON list.

Prints one JSON object on stdout:
    urdf          absolute path of the file loaded
    joint_names   the one-DoF joints in Pinocchio's order (the order of every vector below)
    joint_kinds   "revolute" | "prismatic" | "continuous" per joint
    gravity       Pinocchio's gravity (base frame)
    states        COUNT objects, each with
        q, qd, qdd, tau   the state: q uniform within the limits (or [-pi, pi] for continuous
                          and unlimited joints), qd, qdd, tau standard normal (numpy's
                          default_rng(SEED))
        tip_translation   tip origin in the base frame (3)
        tip_rotation      tip rotation matrix, row-major (3x3)
        jacobian          frame Jacobian, LOCAL_WORLD_ALIGNED, rows [v; w] (6 x n, row-major)
        jdot_qdot         classical acceleration of the tip at qdd = 0, LOCAL_WORLD_ALIGNED,
                          [a; alpha] (6)
        mass_matrix       crba, symmetrised (n x n, row-major)
        coriolis_matrix   computeCoriolisMatrix (n x n, row-major)
        gravity_torque    computeGeneralizedGravity (n)
        rnea              rnea(q, qd, qdd) (n)
        aba               aba(q, qd, tau) (n), null when M is numerically singular
        regressor         computeJointTorqueRegressor(q, qd, qdd) (n x 10 n, row-major; per
                          joint the 10 columns of Inertia.toDynamicParameters)
        dtau_dq, dtau_dqd computeRNEADerivatives(q, qd, qdd) (n x n each, row-major)
        dqdd_dq, dqdd_dqd, dqdd_dtau
                          computeABADerivatives(q, qd, tau) (n x n each), null when M is
                          numerically singular
        dg_dq             computeGeneralizedGravityDerivatives(q) (n x n)
        com               centerOfMass(q) (3)
        com_jacobian      jacobianCenterOfMass(q) (3 x n, row-major)
        centroidal_matrix ccrba(q, qd): A_g, rows [linear; angular] (6 x n, row-major)
        centroidal_bias   computeCentroidalMomentumTimeVariation(q, qd, 0): dA_g qd (6)
        frames            per frame of FRAMES (absent without it): translation, rotation,
                          jacobian and jdot_qdot as for the tip
    parameters    per joint Inertia.toDynamicParameters(), concatenated (10 n)

`--floating` loads the URDF on a free-flying base (`buildModelFromUrdf(path,
JointModelFreeFlyer())`) and prints
    joint_names, joint_kinds, gravity   as above, the free flyer left out
    base_parameters   the base body's Inertia.toDynamicParameters() (10: root link and its
                      fixed children lumped)
    parameters        Inertia.toDynamicParameters() of the base body and every joint's body,
                      concatenated (10 (n + 1), the regressor's columns)
    states            COUNT objects, each with
        q             base position uniform in [-1, 1]^3, orientation uniform (a normalised
                      standard normal quaternion, x y z w), then one angle per joint as above
                      (7 + n)
        v, a, tau     standard normal (6 + n; the base twist in the base frame)
        mass_matrix, coriolis_matrix, gravity_torque, rnea, aba   as above, (6 + n)
        nonlinear_effects  nonLinearEffects(q, v)
        regressor     computeJointTorqueRegressor(q, v, a) ((6 + n) x 10 (n + 1), row-major:
                      the free flyer's body first, then per joint as above)
        dtau_dq, dtau_dv, dqdd_dq, dqdd_dv, dqdd_dtau, dg_dq
                      as above at (q, v, a) and (q, v, tau), (6 + n) x (6 + n), in the free
                      flyer's tangent space (the ABA ones null when M is numerically singular)
        com, com_jacobian, centroidal_matrix, centroidal_bias   as above, in the world
        frames        per frame of FRAMES: translation, rotation, jacobian (6 x (6 + n)) and
                      jdot_qdot in the world (LOCAL_WORLD_ALIGNED), as above

Pinocchio represents a continuous joint by (cos q, sin q) (nq = 2, nv = 1); the script converts,
so every vector above has one entry per joint. Mimic joints are loaded as independent joints.
Exits with status 2 and a message on stderr for a model dynctl's conventions cannot represent
(a floating base, a joint with more than one degree of freedom).
"""

import importlib.metadata
import json
import math
import sys

import numpy as np
import pinocchio as pin

ONE_DOF = {
    "JointModelRX": "revolute",
    "JointModelRY": "revolute",
    "JointModelRZ": "revolute",
    "JointModelRevoluteUnaligned": "revolute",
    "JointModelRUBX": "continuous",
    "JointModelRUBY": "continuous",
    "JointModelRUBZ": "continuous",
    "JointModelRevoluteUnboundedUnaligned": "continuous",
    "JointModelPX": "prismatic",
    "JointModelPY": "prismatic",
    "JointModelPZ": "prismatic",
    "JointModelPrismaticUnaligned": "prismatic",
}


def fail(msg):
    print(f"reference.py: {msg}", file=sys.stderr)
    sys.exit(2)


def resolve(urdf):
    """The absolute path of a URDF given as a path or as `erd:REL`."""
    if not urdf.startswith("erd:"):
        return urdf
    rel = urdf[len("erd:") :]
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        fail("example-robot-data is not installed (run scripts/setup-python.sh)")
    for f in files:
        if str(f).replace("\\", "/").endswith("/robots/" + rel):
            return str(f.locate())
    fail(f"example-robot-data has no file robots/{rel}")


def rows(m):
    return np.asarray(m, dtype=float).tolist()


def frame_values(model, data, q, qd, name):
    """Pose, Jacobian (LOCAL_WORLD_ALIGNED) and classical J̇q̇ of frame `name` at (q, qd)."""
    fid = model.getFrameId(name)
    pin.framesForwardKinematics(model, data, q)
    pose = data.oMf[fid]
    jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    return {
        "translation": pose.translation.tolist(),
        "rotation": rows(pose.rotation),
        "jacobian": rows(jac),
        "jdot_qdot": np.concatenate([acc.linear, acc.angular]).tolist(),
    }


def joint_angles(model, kinds, q, rng, first):
    """Random angles of the one-DoF joints `first..` (indexed by idx_v - idx_v(first)), written
    into Pinocchio's configuration `q` (cos/sin for continuous joints)."""
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    offset = model.joints[first].idx_v
    theta = np.zeros(model.nv - offset)
    for k, jid in enumerate(range(first, model.njoints)):
        jm = model.joints[jid]
        iq, iv = jm.idx_q, jm.idx_v - offset
        if kinds[k] == "continuous":
            theta[iv] = rng.uniform(-math.pi, math.pi)
            q[iq], q[iq + 1] = math.cos(theta[iv]), math.sin(theta[iv])
            continue
        lo, hi = lower[iq], upper[iq]
        if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo and hi - lo < 1e3):
            lo, hi = -math.pi, math.pi
        theta[iv] = rng.uniform(lo, hi)
        q[iq] = theta[iv]
    return theta


def one_dof_joints(model, path, first):
    """Names and kinds of joints `first..`, all one-DoF."""
    names, kinds = [], []
    for jid in range(first, model.njoints):
        short = model.joints[jid].shortname()
        if short not in ONE_DOF:
            fail(f"{path}: joint `{model.names[jid]}` is a {short}, not a one-DoF joint")
        names.append(model.names[jid])
        kinds.append(ONE_DOF[short])
    return names, kinds


def centroidal_values(model, data, q, v):
    """centerOfMass, jacobianCenterOfMass, ccrba's A_g and dA_g v (a = 0) at (q, v)."""
    com = pin.centerOfMass(model, data, q).copy()
    j_com = pin.jacobianCenterOfMass(model, data, q).copy()
    a_g = pin.ccrba(model, data, q, v).copy()
    dh_g = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, np.zeros(model.nv))
    return {
        "com": com.tolist(),
        "com_jacobian": rows(j_com),
        "centroidal_matrix": rows(a_g),
        "centroidal_bias": np.concatenate([dh_g.linear, dh_g.angular]).tolist(),
    }


def floating_main(path, seed, count, frames):
    """The `--floating` mode (see the module's docstring)."""
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    data = model.createData()
    if model.joints[1].shortname() != "JointModelFreeFlyer":
        fail(f"{path}: the root joint is not a free flyer")
    names, kinds = one_dof_joints(model, path, 2)
    for name in frames:
        if not model.existFrame(name):
            fail(f"{path}: no frame `{name}`")
    rng = np.random.default_rng(seed)
    nv = model.nv
    states = []
    for _ in range(count):
        q = pin.neutral(model)
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.standard_normal(4)
        q[3:7] = quat / np.linalg.norm(quat)
        theta = joint_angles(model, kinds, q, rng, 2)
        v, a, tau = (rng.standard_normal(nv) for _ in range(3))
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        singular = np.linalg.cond(m) > 1e12
        dtau = [x.copy() for x in pin.computeRNEADerivatives(model, data, q, v, a)]
        dqdd = [None] * 3
        if not singular:
            dqdd = [rows(x.copy()) for x in pin.computeABADerivatives(model, data, q, v, tau)]
        dg = pin.computeGeneralizedGravityDerivatives(model, data, q).copy()
        states.append(
            {
                "q": np.concatenate([q[:7], theta]).tolist(),
                "v": v.tolist(),
                "a": a.tolist(),
                "tau": tau.tolist(),
                "mass_matrix": rows(m),
                "coriolis_matrix": rows(pin.computeCoriolisMatrix(model, data, q, v)),
                "gravity_torque": pin.computeGeneralizedGravity(model, data, q).tolist(),
                "nonlinear_effects": pin.nonLinearEffects(model, data, q, v).tolist(),
                "rnea": pin.rnea(model, data, q, v, a).tolist(),
                "aba": None if singular else pin.aba(model, data, q, v, tau).tolist(),
                "regressor": rows(pin.computeJointTorqueRegressor(model, data, q, v, a)),
                "dtau_dq": rows(dtau[0]),
                "dtau_dv": rows(dtau[1]),
                "dqdd_dq": dqdd[0],
                "dqdd_dv": dqdd[1],
                "dqdd_dtau": dqdd[2],
                "dg_dq": rows(dg),
                **centroidal_values(model, data, q, v),
                "frames": [frame_values(model, data, q, v, name) for name in frames],
            }
        )
    json.dump(
        {
            "urdf": path,
            "joint_names": names,
            "joint_kinds": kinds,
            "gravity": model.gravity.linear.tolist(),
            "base_parameters": model.inertias[1].toDynamicParameters().tolist(),
            "parameters": np.concatenate(
                [inertia.toDynamicParameters() for inertia in model.inertias[1:]]
            ).tolist(),
            "states": states,
        },
        sys.stdout,
    )
    sys.stdout.write("\n")


def joint_names_main(urdfs):
    """Pinocchio's joint order for each URDF (fixed base), as a JSON list."""
    out = []
    for urdf in urdfs:
        path = resolve(urdf)
        model = pin.buildModelFromUrdf(path)
        out.append({"urdf": path, "joint_names": list(model.names[1:])})
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")


def main(argv):
    if len(argv) == 3 and argv[1] == "--resolve":
        print(resolve(argv[2]))
        return
    if len(argv) >= 3 and argv[1] == "--joint-names":
        joint_names_main(argv[2:])
        return
    if len(argv) == 6 and argv[1] == "--floating":
        frames = argv[5].split(",") if argv[5] else []
        floating_main(resolve(argv[2]), int(argv[3]), int(argv[4]), frames)
        return
    if len(argv) not in (5, 6):
        fail(
            "usage: reference.py URDF TIP SEED COUNT [FRAMES] | reference.py --resolve URDF"
            " | reference.py --joint-names URDF..."
        )
    path, tip, seed, count = resolve(argv[1]), argv[2], int(argv[3]), int(argv[4])
    frames = argv[5].split(",") if len(argv) == 6 else []

    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    if model.nv != model.njoints - 1:
        fail(f"{path}: a joint has more than one degree of freedom (nv = {model.nv})")

    names, kinds = one_dof_joints(model, path, 1)

    for name in [tip] + frames:
        if not model.existFrame(name):
            fail(f"{path}: no frame `{name}`")
    fid = model.getFrameId(tip)

    rng = np.random.default_rng(seed)
    n = model.nv
    states = []
    for _ in range(count):
        # One angle or position per joint (index = idx_v), then Pinocchio's configuration.
        q = pin.neutral(model)
        theta = joint_angles(model, kinds, q, rng, 1)
        qd = rng.standard_normal(n)
        qdd = rng.standard_normal(n)
        tau = rng.standard_normal(n)

        pin.framesForwardKinematics(model, data, q)
        pose = data.oMf[fid]
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)

        pin.forwardKinematics(model, data, q, qd, np.zeros(n))
        pin.updateFramePlacements(model, data)
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)

        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, qd).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        tau_id = pin.rnea(model, data, q, qd, qdd).copy()
        singular = np.linalg.cond(m) > 1e12
        qdd_fd = None if singular else pin.aba(model, data, q, qd, tau).copy().tolist()
        y = pin.computeJointTorqueRegressor(model, data, q, qd, qdd).copy()
        dtau = [x.copy() for x in pin.computeRNEADerivatives(model, data, q, qd, qdd)]
        dqdd = None
        if not singular:
            dqdd = [x.copy() for x in pin.computeABADerivatives(model, data, q, qd, tau)]
        dg = pin.computeGeneralizedGravityDerivatives(model, data, q).copy()
        extra = centroidal_values(model, data, q, qd)
        if frames:
            extra["frames"] = [frame_values(model, data, q, qd, name) for name in frames]

        states.append(
            {
                "q": theta.tolist(),
                "qd": qd.tolist(),
                "qdd": qdd.tolist(),
                "tau": tau.tolist(),
                "tip_translation": pose.translation.tolist(),
                "tip_rotation": rows(pose.rotation),
                "jacobian": rows(jac),
                "jdot_qdot": np.concatenate([acc.linear, acc.angular]).tolist(),
                "mass_matrix": rows(m),
                "coriolis_matrix": rows(c),
                "gravity_torque": g.tolist(),
                "rnea": tau_id.tolist(),
                "aba": qdd_fd,
                "regressor": rows(y),
                "dtau_dq": rows(dtau[0]),
                "dtau_dqd": rows(dtau[1]),
                "dqdd_dq": None if dqdd is None else rows(dqdd[0]),
                "dqdd_dqd": None if dqdd is None else rows(dqdd[1]),
                "dqdd_dtau": None if dqdd is None else rows(dqdd[2]),
                "dg_dq": rows(dg),
                **extra,
            }
        )

    json.dump(
        {
            "urdf": path,
            "joint_names": names,
            "joint_kinds": kinds,
            "gravity": model.gravity.linear.tolist(),
            "parameters": np.concatenate(
                [model.inertias[j].toDynamicParameters() for j in range(1, model.njoints)]
            ).tolist(),
            "states": states,
        },
        sys.stdout,
    )
    sys.stdout.write("\n")


if __name__ == "__main__":
    main(sys.argv)
