"""Rewrite a YOLOv8 ONNX export (opset 13) so OpenCV 4.6's importer runs it.

Two nodes of the export trip OpenCV 4.6 (detector/README.md):
  * Split with unequal sizes (the head's box/class split [64, nc]): OpenCV 4.6
    ignores the `split` sizes input and cuts equal parts. Each such Split
    becomes one Slice per output, with explicit starts/ends on its axis.
  * Mul by a [1, N] stride constant against a [1, 4, N] tensor: OpenCV 4.6
    cannot broadcast it. The constant is tiled to the full [1, 4, N] shape.
Everything else is left as exported; the graph is checked with onnx.checker.

usage: python yolov8_for_opencv46.py IN.onnx OUT.onnx
Prints what it changed; exits 2 on a graph it does not recognise.
"""
import sys

import numpy as np
import onnx
from onnx import helper, numpy_helper, shape_inference


def const_value(graph, name):
    for t in graph.initializer:
        if t.name == name:
            return numpy_helper.to_array(t)
    for n in graph.node:
        if n.op_type == "Constant" and n.output[0] == name:
            for a in n.attribute:
                if a.name == "value":
                    return numpy_helper.to_array(a.t)
    return None


def set_const(graph, name, arr):
    for i, t in enumerate(graph.initializer):
        if t.name == name:
            graph.initializer[i].CopyFrom(numpy_helper.from_array(arr, name))
            return
    for n in graph.node:
        if n.op_type == "Constant" and n.output[0] == name:
            for a in n.attribute:
                if a.name == "value":
                    a.t.CopyFrom(numpy_helper.from_array(arr))
                    return
    raise KeyError(name)


def shapes(model):
    inferred = shape_inference.infer_shapes(model)
    out = {}
    for vi in list(inferred.graph.value_info) + list(inferred.graph.input) + list(inferred.graph.output):
        dims = [d.dim_value if d.HasField("dim_value") else None for d in vi.type.tensor_type.shape.dim]
        out[vi.name] = dims
    return out


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    model = onnx.load(argv[1])
    g = model.graph
    opset = max(o.version for o in model.opset_import if o.domain in ("", "ai.onnx"))
    if opset < 13:
        print("expected opset >= 13, got %d" % opset, file=sys.stderr)
        return 2
    sh = shapes(model)
    changed = 0
    new_nodes = []
    for n in g.node:
        if n.op_type == "Split" and len(n.input) > 1:
            sizes = const_value(g, n.input[1])
            if sizes is None:
                print("Split %s: sizes are not constant" % n.name, file=sys.stderr)
                return 2
            sizes = [int(s) for s in sizes]
            if len(set(sizes)) > 1:
                axis = next((a.i for a in n.attribute if a.name == "axis"), 0)
                start = 0
                for k, (size, out) in enumerate(zip(sizes, n.output)):
                    base = "%s_slice%d" % (n.name, k)
                    for suffix, val in (("starts", start), ("ends", start + size), ("axes", axis)):
                        g.initializer.append(numpy_helper.from_array(np.array([val], dtype=np.int64), base + "_" + suffix))
                    new_nodes.append(helper.make_node("Slice", [n.input[0], base + "_starts", base + "_ends", base + "_axes"],
                                                      [out], name=base))
                    start += size
                print("Split %s sizes %s -> %d Slice" % (n.name, sizes, len(sizes)))
                changed += 1
                continue
        if n.op_type == "Mul":
            for k, name in enumerate(n.input):
                c = const_value(g, name)
                other = sh.get(n.input[1 - k]) if len(n.input) == 2 else None
                if c is None or other is None or None in other or c.ndim >= len(other) or c.size < 2:
                    continue
                full = np.broadcast_to(c, other).astype(c.dtype).copy()
                if full.shape != c.shape:
                    set_const(g, name, full)
                    print("Mul %s: constant %s %s -> %s" % (n.name, name, c.shape, full.shape))
                    changed += 1
        new_nodes.append(n)
    del g.node[:]
    g.node.extend(new_nodes)
    onnx.checker.check_model(model)
    onnx.save(model, argv[2])
    print("wrote %s (%d changes)" % (argv[2], changed))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
