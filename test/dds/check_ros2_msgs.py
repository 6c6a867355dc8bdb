#!/usr/bin/env python3
"""Checks that the ROS 2 interface package tools/dds_bridge/ros2/cpobu_msgs
matches the bridge's IDL field for field: same structs (Name_ <-> Name.msg),
same field order, names (ROS 2 requires lower case, so F1 <-> f1), types and
array sizes. rosidl maps each .msg to the DDS type cpobu_msgs::msg::dds_::Name_
with these fields in this order, which is what the bridge writes (XCDR1 is
positional). usage: check_ros2_msgs.py [--write]  (--write regenerates)."""
import os
import re
import sys

ROOT = os.environ.get("CPOBU_SOURCE_DIR") or os.path.join(os.path.dirname(__file__), "..", "..")
IDL = os.path.join(ROOT, "tools/dds_bridge/idl/cpobu_msgs.idl")
MSG_DIR = os.path.join(ROOT, "tools/dds_bridge/ros2/cpobu_msgs/msg")
PRIM = {"int8": "int8", "uint8": "uint8", "int16": "int16", "int32": "int32", "int64": "int64",
        "float": "float32", "double": "float64", "boolean": "bool"}

def parse_idl(text):
    consts = {m[0]: m[1] for m in re.findall(r"const\s+long\s+(\w+)\s*=\s*(\d+)\s*;", text)}
    structs = {}
    for name, body in re.findall(r"struct\s+(\w+)_\s*\{(.*?)\};", text, re.S):
        fields = []
        for line in body.splitlines():
            comment = line.split("//", 1)[1].strip() if "//" in line else ""
            code = line.split("//", 1)[0].strip()
            if not code:
                continue
            m = re.fullmatch(r"sequence<(\w+)(?:,\s*(\w+))?>\s+(\w+);", code)
            if m:
                bound = f"<={consts.get(m[2], m[2])}" if m[2] else ""
                fields.append((m[3], f"{PRIM[m[1]]}[{bound}]", comment))
                continue
            m = re.fullmatch(r"(\w+)\s+(\w+)(?:\[(\w+)\])?;", code)
            if not m:
                raise SystemExit(f"check_ros2_msgs: cannot read IDL line '{code}'")
            t = PRIM.get(m[1]) or m[1].rstrip("_")
            if m[3]:
                t += f"[{consts.get(m[3], m[3])}]"
            fields.append((m[2], t, comment))
        structs[name] = fields
    return structs

def ros_name(field):
    return field.lower()

def render(fields):
    out = ["# Generated from tools/dds_bridge/idl/cpobu_msgs.idl (check_ros2_msgs.py --write);",
           "# same fields, order and units as the LCM type."]
    for n, t, c in fields:
        out.append(f"{t} {ros_name(n)}" + (f"  # {c}" if c else ""))
    return "\n".join(out) + "\n"

def parse_msg(text):
    fields = []
    for line in text.splitlines():
        code = line.split("#", 1)[0].strip()
        if code:
            t, n = code.split()
            fields.append((n, t))
    return fields

def main():
    structs = parse_idl(open(IDL).read())
    if "--write" in sys.argv:
        for name, fields in structs.items():
            with open(os.path.join(MSG_DIR, name + ".msg"), "w") as f:
                f.write(render(fields))
    bad = 0
    present = {f[:-4] for f in os.listdir(MSG_DIR) if f.endswith(".msg")}
    for name in sorted(set(structs) | present):
        if name not in structs or name not in present:
            print(f"check_ros2_msgs: {name}: only in {'the IDL' if name in structs else 'msg/'}")
            bad += 1
            continue
        want = [(ros_name(n), t) for n, t, _ in structs[name]]
        got = parse_msg(open(os.path.join(MSG_DIR, name + ".msg")).read())
        if want != got:
            print(f"check_ros2_msgs: {name}.msg differs from the IDL:\n  idl {want}\n  msg {got}")
            bad += 1
        for n, _ in got:
            if not re.fullmatch(r"[a-z][a-z0-9_]*", n) or "__" in n or n.endswith("_"):
                print(f"check_ros2_msgs: {name}.{n} is not a valid ROS 2 field name")
                bad += 1
    print(f"check_ros2_msgs: {len(structs)} messages, {len(structs) - bad} passed, {bad} failed")
    return 1 if bad else 0

if __name__ == "__main__":
    sys.exit(main())
