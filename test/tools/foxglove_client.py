"""A Foxglove WebSocket client for the live bridge test: connects to the
bridge, waits for the topics to be advertised, subscribes to a few, decodes
what arrives (protobuf from the advertised schema, JSON) and saves it; then,
after the run, compares it with the run's LCM log.

usage: foxglove_client.py receive --port P --out RECEIVED.json [--timeout S]
       foxglove_client.py compare RECEIVED.json RUN.lcmlog"""
import argparse
import base64
import io
import json
import os
import struct
import sys
import time

SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
MUST_ADVERTISE = ["/camera/0/image", "/camera/0/ground_truth", "/scene/vehicles", "/ego/cycle", "/links"]
WANT = {"/camera/0/image": 3, "/ego/cycle": 3, "helper image": 2}   # messages to collect per subscription
OP_MESSAGE_DATA = 0x01


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def connect(port, timeout_s):
    import websocket
    end = time.monotonic() + timeout_s
    while True:
        try:
            return websocket.create_connection(f"ws://127.0.0.1:{port}", subprotocols=SUBPROTOCOLS, timeout=5)
        except (OSError, websocket.WebSocketException) as e:
            if time.monotonic() > end:
                fail(f"no Foxglove server on port {port}: {e}")
            time.sleep(0.5)


def protobuf_class(name, schema_b64):
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
    pool = descriptor_pool.DescriptorPool()
    for f in descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(schema_b64)).file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(name))


def receive(a):
    import websocket
    ws = connect(a.port, a.timeout)
    print(f"connected, subprotocol {ws.getsubprotocol()}")
    channels, subs, got, server, helper = {}, {}, {}, None, None
    end = time.monotonic() + a.timeout
    while time.monotonic() < end:
        try:
            op, data = ws.recv_data()
        except websocket.WebSocketTimeoutException:
            continue
        except websocket.WebSocketConnectionClosedException:
            fail(f"the bridge closed the connection (the run ended?); advertised: {sorted(channels)}")
        if op == websocket.ABNF.OPCODE_TEXT:
            m = json.loads(data)
            if m.get("op") == "serverInfo":
                server = m
            elif m.get("op") == "advertise":
                for c in m["channels"]:
                    channels[c["topic"]] = c
        elif op == websocket.ABNF.OPCODE_BINARY and data[0] == OP_MESSAGE_DATA:
            sub, t_ns = struct.unpack_from("<IQ", data, 1)
            topic = subs[sub]
            c = channels[topic]
            payload = data[13:]
            if c["encoding"] == "protobuf":
                msg = c["_cls"].FromString(payload)
                rec = {"topic": topic, "t_ns": t_ns, "sec": msg.timestamp.seconds, "nsec": msg.timestamp.nanos,
                       "format": msg.format, "data": base64.b64encode(msg.data).decode()}
            else:
                rec = {"topic": topic, "t_ns": t_ns, "json": json.loads(payload)}
            got.setdefault(topic, []).append(rec)
        if helper is None:   # the first helper whose arrived frames are advertised
            helper = next((t for t in channels if t.startswith("/ego/helper/") and t.endswith("/image")), None)
        wanted = [t for t in ("/camera/0/image", "/ego/cycle", helper) if t in channels]
        for t in wanted:
            if t not in subs.values():
                sid = len(subs) + 1
                c = channels[t]
                if c["encoding"] == "protobuf":
                    c["_cls"] = protobuf_class(c["schemaName"], c["schema"])
                subs[sid] = t
                ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": sid, "channelId": c["id"]}]}))
                print(f"subscribed to {t} ({c['schemaName']}, {c['encoding']})")
        done = all(len(got.get(t, [])) >= WANT["helper image" if t.startswith("/ego/helper/") else t] for t in wanted)
        if done and len(wanted) == 3 and all(t in channels for t in MUST_ADVERTISE):
            break
    ws.close()
    if server is None:
        fail("no serverInfo")
    missing = [t for t in MUST_ADVERTISE if t not in channels]
    if missing:
        fail(f"not advertised: {missing} (advertised: {sorted(channels)})")
    for t, c in channels.items():
        print(f"  advertised {t}: {c['schemaName']} ({c['encoding']})")
    with open(a.out, "w") as f:
        json.dump({"channels": {t: {k: v for k, v in c.items() if not k.startswith("_")} for t, c in channels.items()},
                   "received": got}, f)
    for t, recs in got.items():
        print(f"received {len(recs)} messages on {t}")
    if helper is None or not got.get(helper):
        fail("no helper frame arrived over the bridge")
    short = {t: len(got.get(t, [])) for t in ("/camera/0/image", "/ego/cycle", helper)
             if len(got.get(t, [])) < WANT["helper image" if t.startswith("/ego/helper/") else t]}
    if short:
        fail(f"too few messages: {short}")
    return 0


def compare(a):
    """Each received image is, byte for byte, a frame of the log with its
    capture time; each cycle report carries a cycle of the log."""
    sys.path.insert(0, os.path.join(os.environ["CPOBU_BUILD_DIR"], "lcmtypes", "python"))
    import lcm
    from cp import camera_frame_t, ego_cycle_t, helper_frame_t
    from PIL import Image

    rec = json.load(open(a.received))["received"]
    frames, cycles = {}, {}
    fps = {camera_frame_t._get_packed_fingerprint(): camera_frame_t, ego_cycle_t._get_packed_fingerprint(): ego_cycle_t,
           helper_frame_t._get_packed_fingerprint(): helper_frame_t}
    for ev in lcm.EventLog(a.log, "r"):
        cls = fps.get(bytes(ev.data[:8]))
        if cls is None:
            continue
        m = cls.decode(bytes(ev.data))
        if cls is camera_frame_t:
            frames[(f"/camera/{m.vehicle_id}/image", m.capture_utime)] = bytes(m.jpeg[: m.jpeg_size])
        elif cls is helper_frame_t:
            frames[(f"/ego/helper/{m.helper_id}/image", m.capture_utime)] = bytes(m.jpeg[: m.jpeg_size])
        else:
            cycles[m.seq] = m
    n_img = 0
    for topic, msgs in rec.items():
        for r in msgs:
            if "data" in r:
                key = (topic, r["sec"] * 1_000_000 + r["nsec"] // 1000)
                if key not in frames:
                    fail(f"{topic}: no frame captured at {key[1]} us in the log")
                if base64.b64decode(r["data"]) != frames[key] or r["format"] != "jpeg":
                    fail(f"{topic}: image at {key[1]} differs from the log's frame")
                Image.open(io.BytesIO(frames[key])).load()
                n_img += 1
            else:
                j = r["json"]
                c = cycles.get(j["seq"])
                if c is None:
                    fail(f"/ego/cycle seq {j['seq']} not in the log")
                sel = list(c.selected_ids[: c.n_selected])
                if (j["total_us"], j["deadline_us"], j["selected_ids"]) != (c.total_us, c.deadline_us, sel) or \
                        j["margin_us"] != c.deadline_us - c.total_us or len(j["candidates"]) != c.n_candidates:
                    fail(f"/ego/cycle seq {j['seq']}: {j} does not match the log's cycle")
    print(f"compare: {n_img} images identical to the log's frames, "
          f"{len(rec.get('/ego/cycle', []))} cycle reports match the log")
    return 0


def main():
    ap = argparse.ArgumentParser()
    sp = ap.add_subparsers(dest="cmd", required=True)
    r = sp.add_parser("receive")
    r.add_argument("--port", type=int, required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--timeout", type=float, default=40)
    c = sp.add_parser("compare")
    c.add_argument("received")
    c.add_argument("log")
    a = ap.parse_args()
    return receive(a) if a.cmd == "receive" else compare(a)


if __name__ == "__main__":
    sys.exit(main())
