#!/usr/bin/env python3
"""Writes robots/quad_panda.urdf: a 32-DoF kinematic tree for stress-testing the generator.

A torso (waist yaw, vertical lift) carries a 2-DoF pan-tilt head and four Panda arms (7 DoF
each, hand fixed, no fingers), each arm copied from robots/panda.urdf (Franka kinematics, Gaz et
al. 2019 inertias) with its joint and link names prefixed. Run from the repository root.

`make_quad_panda.py ARMS OUT` writes a tree with ARMS arms (2 + 2 + 7 ARMS joints, e.g. 6 arms:
46 DoF) to OUT instead, for the compile-cost measurements of larger trees.
"""
import math
import re
import sys
import xml.etree.ElementTree as ET

arms = int(sys.argv[1]) if len(sys.argv) > 1 else 4
path = sys.argv[2] if len(sys.argv) > 2 else "robots/quad_panda.urdf"
name = "quad_panda" if arms == 4 else f"panda_tree_{arms}"

src = ET.parse("robots/panda.urdf").getroot()
keep_links = [f"panda_link{i}" for i in range(1, 9)] + ["panda_hand", "panda_hand_tcp"]
keep_joints = [f"panda_joint{i}" for i in range(1, 9)] + ["panda_hand_joint", "panda_hand_tcp_joint"]

def text(e):
    return ET.tostring(e, encoding="unicode").strip()

out = ['<?xml version="1.0"?>',
       "<!--",
       "  quad_panda: a 32-DoF tree (waist yaw + lift, pan-tilt head, four 7-DoF Panda arms) used",
       "  to measure code generation on a large tree. Written by scripts/make_quad_panda.py from",
       "  robots/panda.urdf (Franka Control Interface kinematics; arm inertias from Gaz et al.,",
       "  IEEE RA-L 2019); torso and head masses and inertias are chosen here (uniform boxes).",
       "-->",
       f'<robot name="{name}">',
       '  <link name="world"/>',
       '  <joint name="waist" type="revolute"><parent link="world"/><child link="pelvis"/>'
       '<origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>'
       '<limit lower="-3" upper="3" effort="300" velocity="2"/></joint>',
       '  <link name="pelvis"><inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="12"/>'
       '<inertia ixx="0.2" iyy="0.2" izz="0.15" ixy="0" ixz="0" iyz="0"/></inertial></link>',
       '  <joint name="lift" type="prismatic"><parent link="pelvis"/><child link="torso"/>'
       '<origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>'
       '<limit lower="0" upper="0.5" effort="1000" velocity="0.3"/></joint>',
       '  <link name="torso"><inertial><origin xyz="0 0 0.3" rpy="0 0 0"/><mass value="20"/>'
       '<inertia ixx="0.9" iyy="0.9" izz="0.4" ixy="0" ixz="0" iyz="0"/></inertial></link>',
       '  <joint name="head_pan" type="revolute"><parent link="torso"/><child link="neck"/>'
       '<origin xyz="0 0 0.7" rpy="0 0 0"/><axis xyz="0 0 1"/>'
       '<limit lower="-1.5" upper="1.5" effort="20" velocity="2"/></joint>',
       '  <link name="neck"><inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="0.5"/>'
       '<inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>',
       '  <joint name="head_tilt" type="revolute"><parent link="neck"/><child link="head"/>'
       '<origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>'
       '<limit lower="-1" upper="1" effort="20" velocity="2"/></joint>',
       '  <link name="head"><inertial><origin xyz="0.02 0 0.08" rpy="0 0 0"/><mass value="2"/>'
       '<inertia ixx="0.01" iyy="0.01" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial></link>']
for k in range(arms):
    yaw = k * 2 * math.pi / arms
    pre = f"arm{k}_"
    out.append(f'  <joint name="{pre}mount" type="fixed"><parent link="torso"/>'
               f'<child link="{pre}panda_link0"/>'
               f'<origin xyz="{0.2 * math.cos(yaw):.6f} {0.2 * math.sin(yaw):.6f} 0.5" '
               f'rpy="{math.pi / 2} 0 {yaw + math.pi / 2}"/></joint>')
    out.append(f'  <link name="{pre}panda_link0"/>')
    for e in src:
        if (e.tag == "link" and e.get("name") in keep_links) or (e.tag == "joint" and e.get("name") in keep_joints):
            s = text(e)
            s = re.sub(r'(name|link)="(panda_[a-z0-9_]+)"', lambda m: f'{m.group(1)}="{pre}{m.group(2)}"', s)
            out.append("  " + s)
out.append("</robot>")
open(path, "w").write("\n".join(out) + "\n")
