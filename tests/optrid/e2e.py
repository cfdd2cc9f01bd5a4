#!/usr/bin/env python3
"""End-to-end tests of optrid: real processes, real LCM over udpm://.

    python e2e.py CASE --optrid BIN --types DIR --work DIR [--replay BIN] [--house DIR]

Every case runs in a private network namespace that this script creates
(``ip netns add``, then lo up and the 224.0.0.0/4 route inside it) and
deletes on every exit path: the script re-executes itself inside the
namespace with ``ip netns exec``, so every publisher, subscriber, daemon and
LCM tool it starts lives there, and multicast never reaches the host's
interfaces.  Needs root.

Publishers and subscribers use PyPI ``lcm``.  The oracle is independent of
optrid: keypoints are made by cv2.projectPoints (pip's OpenCV, not the
Debian OpenCV optrid links), undistorted by cv2.undistortPoints run to
convergence (1e-13 px), and triangulated by the ``optri`` Python package
(the same C core, called directly).  Every daemon is started with SIGINT and
SIGTERM ignored and blocked, as a daemon started from ``make test &`` or a
careless supervisor would inherit them: it must install its own handlers.

Cases (one CTest test each): load, malformed, calibration, two_daemons,
signals, logs, replay, startup.
"""

import argparse
import os
import random
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

NS_PREFIX = "optri-e2e-"
# The test's own clients (publishers, subscribers) ask for a large socket
# buffer; optrid is started as a user starts it, on LCM's default URL
# (DEFAULT_URL, without recv_buf_size: optrid chooses its own).
URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


class TestFailure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise TestFailure(what)


def note(msg):
    print(f"[e2e] {msg}", flush=True)


# ---------------------------------------------------------------------------
# The namespace (outside), and the guard that we are in it (inside).


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, **kw)


def sweep_stale_namespaces():
    """Delete namespaces an earlier run left behind when it was killed
    (SIGKILL leaves no chance to clean up): only those whose creator's pid
    no longer exists."""
    out = subprocess.run(["ip", "netns", "list"], stdout=subprocess.PIPE, text=True).stdout
    for line in out.splitlines():
        name = line.split()[0] if line.split() else ""
        if not name.startswith(NS_PREFIX):
            continue
        pid = name.rsplit("-", 1)[-1]
        if pid.isdigit() and not os.path.exists(f"/proc/{pid}"):
            subprocess.run(["ip", "netns", "del", name])


def outside(args, argv):
    if os.geteuid() != 0:
        print("FAIL: the optrid end-to-end tests need root: each creates its own network "
              "namespace (ip netns add) for LCM multicast", file=sys.stderr)
        return 1
    sweep_stale_namespaces()
    name = f"{NS_PREFIX}{args.case[:16]}-{os.getpid()}"
    child = None

    def forward(signum, frame):
        if child is not None and child.poll() is None:
            child.send_signal(signum)
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, forward)
    signal.signal(signal.SIGINT, forward)
    try:
        run(["ip", "netns", "add", name])
        run(["ip", "-n", name, "link", "set", "lo", "up"])
        run(["ip", "-n", name, "route", "add", "224.0.0.0/4", "dev", "lo"])
        child = subprocess.Popen(["ip", "netns", "exec", name, sys.executable,
                                  os.path.abspath(__file__), "--inside"] + argv)
        return child.wait()
    except KeyboardInterrupt:
        if child is not None:
            try:
                child.wait(timeout=20)
            except subprocess.TimeoutExpired:
                child.kill()
        return 1
    finally:
        subprocess.run(["ip", "netns", "del", name])


def assert_private_namespace():
    """Refuse to touch LCM unless the only network interface is lo: then
    multicast cannot leave this namespace."""
    ifaces = sorted(os.listdir("/sys/class/net"))
    check(ifaces == ["lo"], f"not in a private network namespace (interfaces: {ifaces})")


# ---------------------------------------------------------------------------
# Rigs, keypoints and the oracle.

np = cv2 = optri = lcm = T = None  # imported inside the namespace


def look_at(centre, target, up=(0.0, -1.0, 0.0)):
    z = np.asarray(target, float) - np.asarray(centre, float)
    z /= np.linalg.norm(z)
    x = np.cross(np.asarray(up, float), z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.vstack([x, y, z])


LENSES = {
    "none": [],
    "barrel": [-0.21, 0.05, 1e-3, -5e-4, 0.01],
    "strong": [-0.35, 0.12, 2e-3, 1e-3, -0.02],
    "rational": [-0.25, 0.08, 5e-4, -2e-4, 0.0, 0.01, 0.002, 0.001],
}


def make_rig(name, n_cams, lenses, seed, p_only=()):
    """n_cams cameras on an arc around a scene at the origin, ~1000 x 800
    px, focal ~800 px; lenses[k] names camera k's distortion; cameras in
    p_only are written to the file as P only (no lens)."""
    rng = np.random.default_rng(seed)
    cams = []
    for k in range(n_cams):
        az = np.radians(-40.0 + 80.0 * k / max(n_cams - 1, 1)) + rng.uniform(-0.05, 0.05)
        centre = np.array([4.5 * np.sin(az), rng.uniform(-0.6, 0.6), -4.5 * np.cos(az)])
        f = 800.0 + rng.uniform(-40, 40)
        K = np.array([[f, 0.0, 500.0 + rng.uniform(-5, 5)],
                      [0.0, f * (1 + rng.uniform(-0.003, 0.003)), 400.0 + rng.uniform(-5, 5)],
                      [0.0, 0.0, 1.0]])
        R = look_at(centre, (0.1, -0.1, 0.2))
        t = -R @ centre
        lens = "none" if k in p_only else lenses[k % len(lenses)]
        cams.append(dict(name=f"{name}_c{k}", K=K, R=R, t=t, D=np.array(LENSES[lens]),
                         p_only=k in p_only))
    return dict(name=name, version=1, cameras=cams)


def P_of(cam):
    return cam["K"] @ np.hstack([cam["R"], cam["t"].reshape(3, 1)])


def fmt_matrix(m, rows, cols):
    vals = ", ".join(repr(float(v)) for v in np.asarray(m, float).ravel())
    return f"!!opencv-matrix {{ rows: {rows}, cols: {cols}, dt: d, data: [ {vals} ] }}"


def rig_yaml(rigs):
    lines = ["%YAML:1.0", "---", "rigs:"]
    for rig in rigs:
        lines += [f"   - name: {rig['name']}", f"     version: {rig['version']}", "     cameras:"]
        for c in rig["cameras"]:
            lines.append(f"        - name: {c['name']}")
            lines.append("          width: 1000")
            lines.append("          height: 800")
            if c["p_only"]:
                lines.append(f"          P: {fmt_matrix(P_of(c), 3, 4)}")
                continue
            lines.append(f"          K: {fmt_matrix(c['K'], 3, 3)}")
            lines.append(f"          R: {fmt_matrix(c['R'], 3, 3)}")
            lines.append(f"          t: {fmt_matrix(c['t'], 3, 1)}")
            if len(c["D"]):
                lines.append(f"          D: {fmt_matrix(c['D'], 1, len(c['D']))}")
    return "\n".join(lines) + "\n"


def rig_message(rig, version):
    m = T.rig_calibration_t()
    m.utime = int(time.time() * 1e6)
    m.rig = rig["name"]
    m.version = version
    m.num_cameras = len(rig["cameras"])
    for c in rig["cameras"]:
        cm = T.camera_t()
        cm.name = c["name"]
        cm.width, cm.height = 1000, 800
        cm.K = [list(map(float, r)) for r in c["K"]]
        cm.R = [list(map(float, r)) for r in c["R"]]
        cm.t = [float(v) for v in c["t"]]
        cm.num_distortion = len(c["D"])
        cm.distortion = [float(v) for v in c["D"]]
        m.cameras.append(cm)
    return m.encode()


def scene(n, seed):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-1.6, 1.6, n), rng.uniform(-1.2, 1.2, n),
                            rng.uniform(-1.0, 1.0, n)])


def raw_pixels(cam, X):
    """OpenCV's forward model: world points to raw (distorted) pixels."""
    rvec, _ = cv2.Rodrigues(cam["R"])
    D = cam["D"] if len(cam["D"]) else None
    uv, _ = cv2.projectPoints(np.asarray(X, float).reshape(-1, 1, 3), rvec, cam["t"], cam["K"], D)
    return uv.reshape(-1, 2)


def keypoints(rig, cams, X, sigma, seed):
    """(n, 3, 2) float32 raw keypoints of X in cameras cams, with noise."""
    rng = np.random.default_rng(seed)
    uv = np.stack([raw_pixels(rig["cameras"][c], X) for c in cams], axis=1)
    return (uv + sigma * rng.standard_normal(uv.shape)).astype(np.float32)


def oracle(rig, cams, uv32):
    """The 3-D points optrid must answer: undistort to convergence with
    pip's OpenCV, then the optri package's batch call."""
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 1000, 1e-13)
    views = []
    for k, c in enumerate(cams):
        cam = rig["cameras"][c]
        x = uv32[:, k, :].astype(np.float64)
        if len(cam["D"]):
            x = cv2.undistortPoints(x.reshape(-1, 1, 2), cam["K"], cam["D"], None, None, cam["K"],
                                    criteria=crit).reshape(-1, 2)
        views.append(x)
    res = optri.triangulate([P_of(rig["cameras"][c]) for c in cams], views, method="optimal")
    # A triplet has all three views: a NaN or Inf keypoint is bad input to
    # optrid (the core's mask says so), where the Python API would take a
    # NaN pair for a view the point lacks.
    bad = ~np.isfinite(uv32.astype(np.float64)).all(axis=(1, 2))
    points, err, status = res.points.copy(), res.err_px2.copy(), np.asarray(res.status).copy()
    points[bad], err[bad], status[bad] = np.nan, np.nan, optri.Status.ERR_NONFINITE
    return points, err, status


# ---------------------------------------------------------------------------
# The wire: a fast numpy encoder and decoder, each checked against lcm-gen's
# Python code (check_codec) before a case relies on it.


def fingerprint(cls):
    return cls._get_packed_fingerprint()


def encode_triplets(seq, rig, cams, point_id, uv32, utime=None, num_points=None):
    n = len(point_id) if num_points is None else num_points
    rb = rig.encode()
    head = (fingerprint(T.keypoint_triplets_t)
            + struct.pack(">qqI", utime if utime is not None else 1000 * seq, seq, len(rb) + 1)
            + rb + b"\0" + struct.pack(">bbbi", *cams, n))
    return (head + np.asarray(point_id, ">i8").tobytes()
            + np.asarray(uv32, ">f4").reshape(-1).tobytes())


def decode_points(buf):
    """A points3d_t as a dict of numpy arrays."""
    check(buf[:8] == fingerprint(T.points3d_t), "an answer is not a points3d_t")
    utime, seq, rlen = struct.unpack_from(">qqI", buf, 8)
    o = 28
    rig = buf[o:o + rlen - 1].decode()
    o += rlen
    cams = struct.unpack_from(">bbb", buf, o)
    out_seq, version, n = struct.unpack_from(">qqi", buf, o + 3)
    o += 3 + 20
    pid = np.frombuffer(buf, ">i8", n, o)
    o += 8 * n
    xyz = np.frombuffer(buf, ">f8", 3 * n, o).reshape(n, 3)
    o += 24 * n
    err = np.frombuffer(buf, ">f4", n, o)
    o += 4 * n
    st = np.frombuffer(buf, "i1", n, o)
    o += n
    mstatus, latency, dlen = struct.unpack_from(">biI", buf, o)
    detail = buf[o + 9:o + 9 + dlen - 1].decode()
    o += 9 + dlen
    (ilen,) = struct.unpack_from(">I", buf, o)
    daemon = buf[o + 4:o + 4 + ilen - 1].decode()
    check(o + 4 + ilen == len(buf), "answer length mismatch")
    return dict(utime=utime, seq=seq, rig=rig, cameras=cams, out_seq=out_seq, version=version,
                n=n, point_id=pid, xyz=xyz, err=err, status=st, message_status=mstatus,
                latency_us=latency, detail=detail, daemon=daemon)


def check_codec():
    """Our fast codec against lcm-gen's: same bytes out, same fields in."""
    rng = np.random.default_rng(1)
    uv = rng.uniform(0, 1000, (7, 3, 2)).astype(np.float32)
    pid = np.arange(7) * 3 + 11
    m = T.keypoint_triplets_t()
    m.utime, m.seq, m.rig, m.cameras, m.num_points = 5000, 5, "abc", [1, 2, 0], 7
    m.point_id = [int(v) for v in pid]
    m.uv = [[[float(uv[i, k, c]) for c in range(2)] for k in range(3)] for i in range(7)]
    check(m.encode() == encode_triplets(5, "abc", (1, 2, 0), pid, uv, utime=5000),
          "the test's encoder disagrees with lcm-gen's")
    a = T.points3d_t()
    a.utime, a.seq, a.rig, a.cameras, a.out_seq, a.calibration_version = 9, 8, "r", [3, 4, 5], 7, 6
    a.num_points = 2
    a.point_id = [1, 2]
    a.xyz = [[1.5, 2.5, 3.5], [4.0, -5.0, 6.25]]
    a.err_px2 = [0.5, 0.25]
    a.status = [0, -3]
    a.message_status, a.latency_us, a.detail, a.daemon = 0, 1234, "why", "h:42"
    d = decode_points(a.encode())
    check(d["seq"] == 8 and d["rig"] == "r" and d["cameras"] == (3, 4, 5) and d["out_seq"] == 7
          and d["version"] == 6 and list(d["point_id"]) == [1, 2]
          and d["xyz"].tolist() == a.xyz and d["err"].tolist() == a.err_px2
          and list(d["status"]) == [0, -3] and d["latency_us"] == 1234 and d["detail"] == "why"
          and d["daemon"] == "h:42",
          "the test's decoder disagrees with lcm-gen's")


# ---------------------------------------------------------------------------
# Processes and the bus.


def hostile_signals():
    """What a daemon may inherit: SIGINT and SIGTERM ignored and blocked."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})


def daemon_env():
    """The environment of a daemon started as a user starts it: LCM's
    default URL, whatever the shell that runs the tests exports."""
    env = dict(os.environ)
    env.pop("LCM_DEFAULT_URL", None)
    return env


class Daemon:
    """optrid as a user starts it: no --lcm-url (LCM's default, udpm with
    no recv_buf_size), SIGINT and SIGTERM inherited ignored and blocked.
    `extra` may add options (a case that needs another URL says so)."""

    def __init__(self, args, name, config, *extra, threads=2):
        self.name = name
        self.stderr_path = os.path.join(args.work, f"{name}.stderr")
        self.err = open(self.stderr_path, "w")
        cmd = [args.optrid, "--config", config, "--status-period", "0.2",
               "--threads", str(threads)] + list(extra)
        note(f"start {name}: {' '.join(cmd)}")
        self.proc = subprocess.Popen(cmd, stdout=self.err, stderr=self.err, env=daemon_env(),
                                     preexec_fn=hostile_signals)

    def stop(self, sig=signal.SIGTERM, timeout=120):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise TestFailure(f"{self.name} did not exit within {timeout} s of {sig!r}")
        self.err.close()
        return rc

    def log(self):
        try:
            with open(self.stderr_path) as f:
                return f.read()
        except OSError:
            return ""


SO_RCVBUFFORCE = getattr(socket, "SO_RCVBUFFORCE", 33)


def force_client_buffers(bytes_=16 << 20):
    """The test's own receive sockets (LCM's, bound to port 7667) get a
    buffer past net.core.rmem_max (the tests run as root): a stock host's
    cap must not make the test's subscriber drop the answers it checks."""
    for fd in os.listdir("/proc/self/fd"):
        try:
            s = socket.socket(fileno=os.dup(int(fd)))
        except OSError:
            continue
        try:
            if s.type == socket.SOCK_DGRAM and s.family == socket.AF_INET \
                    and s.getsockname()[1] == 7667:
                s.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, bytes_)
        except OSError:
            pass
        finally:
            s.close()


class Bus:
    """A subscriber on its own thread: keeps (channel, bytes) of every
    answer and status."""

    def __init__(self, answer_regex="OPTRI_POINTS.*", status_channel="OPTRI_STATUS"):
        self.lc = lcm.LCM(URL)
        self.lock = threading.Lock()
        self.answers = []
        self.statuses = []
        for regex, sink in ((answer_regex, self.answers), (status_channel, self.statuses)):
            sub = self.lc.subscribe(regex, self._sink(sink))
            sub.set_queue_capacity(1000000)
        force_client_buffers()
        self.running = True
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _sink(self, sink):
        def handler(channel, data):
            with self.lock:
                sink.append((channel, data))
        return handler

    def _loop(self):
        while self.running:
            self.lc.handle_timeout(50)

    def close(self):
        self.running = False
        self.thread.join()

    def count(self):
        with self.lock:
            return len(self.answers)

    def wait(self, pred, timeout, what):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self.lock:
                if pred(self):
                    return
            time.sleep(0.01)
        raise TestFailure(f"timed out after {timeout} s waiting for {what}")

    def statuses_of(self, daemon_id=None):
        with self.lock:
            out = [T.daemon_status_t.decode(d) for _, d in self.statuses]
        return [s for s in out if daemon_id is None or s.daemon == daemon_id]

    def wait_first_status(self, n_daemons=1, timeout=60):
        self.wait(lambda b: len({T.daemon_status_t.decode(d).daemon for _, d in b.statuses})
                  >= n_daemons, timeout, "the daemons' first status")

    def final_status(self, timeout=60):
        self.wait(lambda b: any(T.daemon_status_t.decode(d).exiting for _, d in b.statuses),
                  timeout, "the last status (exiting = 1)")
        return [s for s in self.statuses_of() if s.exiting]


def publish_windowed(pub, bus, msgs, window=16, timeout=120):
    """Publish (channel, bytes) pairs, never more than `window` ahead of the
    answers: the socket buffers then always have room, so a loaded machine
    slows the test down instead of dropping datagrams."""
    base = bus.count()
    for i, (ch, b) in enumerate(msgs):
        if i >= window:
            bus.wait(lambda x, i=i: len(x.answers) - base >= i - window + 1, timeout,
                     f"answer {i - window + 1} of {len(msgs)}")
        pub.publish(ch, b)
    bus.wait(lambda x: len(x.answers) - base >= len(msgs), timeout,
             f"all {len(msgs)} answers")


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def compare_with_oracle(ans, ref, what):
    """Equal to the oracle: same statuses, same points to what the
    undistortion criteria allow (optrid stops at 1e-8 px, the oracle at
    1e-13 px: < 1e-9 of the scene), err_px2 to float rounding."""
    xyz, err, status = ref
    check(ans["n"] == len(xyz), f"{what}: {ans['n']} points, oracle {len(xyz)}")
    check(np.array_equal(ans["status"].astype(int), status.astype(int)),
          f"{what}: statuses differ from the oracle at "
          f"{np.flatnonzero(ans['status'].astype(int) != status.astype(int))[:5]}")
    has = status >= 0
    d = np.linalg.norm(ans["xyz"][has] - xyz[has], axis=1) / (1.0 + np.linalg.norm(xyz[has], axis=1))
    check(not len(d) or d.max() <= 1e-9, f"{what}: worst relative 3-D difference {d.max():.3g}")
    e = np.abs(ans["err"][has].astype(float) - err[has]) / (1e-9 + err[has])
    check(not len(e) or e.max() <= 2e-6, f"{what}: worst relative err_px2 difference {e.max():.3g}")
    return float(d.max()) if len(d) else 0.0


# ---------------------------------------------------------------------------
# Cases.


class Burners:
    """A busy machine: one CPU-bound process per core, at the default nice,
    for as long as the `with` block runs."""

    def __enter__(self):
        self.procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                      for _ in range(os.cpu_count() or 2)]
        return self

    def __exit__(self, *exc):
        for p in self.procs:
            p.kill()
            p.wait()


def run_load(args, extra=(), what="the default start", stagger=False):
    """4 rigs x 30 Hz x 2000 points for 10 s with garbage mixed in (random
    bytes and truncated messages on a channel of their own), published while
    the machine is busy with one CPU burner per core.  optrid is started as a
    user starts it (LCM's default URL) plus `extra`.

    Every message must get exactly one answer: with points, or `overloaded`
    (a legitimate answer when the workers cannot keep up, e.g. under the
    sanitizers), or `malformed` for the garbage.  None may be lost: optrid
    received every one, the kernel dropped nothing on its socket, and no
    sequence gap was seen.  The four rigs publish at the same instant of
    each tick, or with `stagger` a quarter of a tick apart.  Runs in both builds (plain and ASan+UBSan): the
    sanitizer build is where a race in the queue would show."""
    rigs = [make_rig(f"r{i}", 4 + i % 2, ["barrel", "none", "strong", "rational"], 100 + i,
                     p_only=(3,) if i == 1 else ()) for i in range(4)]
    config = os.path.join(args.work, "rigs.yaml")
    write(config, rig_yaml(rigs))
    n_points, rate, seconds, pool = 2000, 30.0, 10.0, 4
    sets = {}
    for i, rig in enumerate(rigs):
        n_c = len(rig["cameras"])
        for j in range(pool):
            cams = tuple(int(c) for c in np.random.default_rng(10 * i + j).permutation(n_c)[:3])
            uv = keypoints(rig, cams, scene(n_points, 1000 * i + j), 0.5, 7 * i + j)
            pid = np.arange(n_points, dtype=np.int64) + 1000000 * j
            body = encode_triplets(0, rig["name"], cams, pid, uv)
            sets[(i, j)] = dict(cams=cams, uv=uv, pid=pid, ref=oracle(rig, cams, uv),
                                tail=body[8 + 8 + 8:])
    note("oracle ready")
    junk_rng = random.Random(11)

    bus = Bus()
    daemon = Daemon(args, "optrid", config, *extra)
    pub = lcm.LCM(URL)
    bus.wait_first_status()
    n_ticks = int(rate * seconds)
    late = junk_seq = noise = 0
    with Burners():
        t0 = time.monotonic()
        t_start_us = int(time.time() * 1e6)
        for k in range(n_ticks):
            target = t0 + k / rate
            now = time.monotonic()
            if now < target:
                time.sleep(target - now)
            elif now - target > 0.1:
                late += 1
            for i in range(4):
                if stagger and i > 0:
                    wait = target + i / (4 * rate) - time.monotonic()
                    if wait > 0:
                        time.sleep(wait)
                s = sets[(i, k % pool)]
                # seq k: fingerprint, utime, seq, then the cached rest.
                msg = (fingerprint(T.keypoint_triplets_t) + struct.pack(">qq", 1000 * k, k)
                       + s["tail"])
                pub.publish(f"OPTRI_TRIPLETS_r{i}", msg)
            if k % 5 == 0:
                junk_seq += 1
                cut = encode_triplets(junk_seq, "r0", (0, 1, 2), np.arange(50),
                                      np.zeros((50, 3, 2), np.float32))
                pub.publish("OPTRI_TRIPLETS_junk", cut[:junk_rng.randint(40, len(cut) - 1)])
            if k % 5 == 2:
                noise += 1
                pub.publish("OPTRI_TRIPLETS_junk",
                            bytes(junk_rng.getrandbits(8) for _ in range(junk_rng.randint(0, 300))))
        elapsed = time.monotonic() - t0
        sent = 4 * n_ticks + junk_seq + noise
        note(f"sent {sent} messages in {elapsed:.1f} s ({late} ticks more than 0.1 s late), "
             f"{junk_seq + noise} of them garbage")
        try:
            bus.wait(lambda b: len(b.answers) >= sent, 120, "answers to every message")
        except TestFailure as e:
            note(f"{e}: {bus.count()} of {sent} answers; accounting below")
    rc = daemon.stop()
    final = bus.final_status()
    bus.close()
    check(rc == 0, f"optrid exited {rc}:\n{daemon.log()}")
    check(len(final) == 1, f"{len(final)} last statuses")
    st = final[0]

    answers = [(ch, decode_points(b)) for ch, b in bus.answers]
    per_channel = {f"OPTRI_TRIPLETS_r{i}": set() for i in range(4)}
    junk_seqs, noise_answers = set(), 0
    out_seqs = set()
    ok = overloaded = 0
    worst = 0.0
    latencies = []
    for ch, a in answers:
        inch = ch.replace("POINTS", "TRIPLETS")
        check(a["out_seq"] not in out_seqs, f"out_seq {a['out_seq']} twice")
        out_seqs.add(a["out_seq"])
        check(a["daemon"] == st.daemon, f"{ch}: answered by {a['daemon']!r}, not {st.daemon}")
        if inch == "OPTRI_TRIPLETS_junk":
            check(a["message_status"] == T.points3d_t.MESSAGE_MALFORMED and a["n"] == 0,
                  f"garbage answered {a['message_status']} ({a['detail']})")
            if a["seq"] == 0:
                noise_answers += 1
            else:
                check(a["seq"] not in junk_seqs, f"junk seq {a['seq']} answered twice")
                junk_seqs.add(a["seq"])
            continue
        check(inch in per_channel, f"an answer on {ch}")
        check(a["seq"] not in per_channel[inch], f"{ch}: seq {a['seq']} answered twice")
        check(0 <= a["seq"] < n_ticks, f"{ch}: seq {a['seq']} was never sent")
        per_channel[inch].add(a["seq"])
        i = int(ch[-1])
        s = sets[(i, a["seq"] % pool)]
        check(a["rig"] == f"r{i}" and a["cameras"] == s["cams"], f"{ch}: header not echoed")
        check(a["version"] == 1, f"{ch}: calibration_version {a['version']}")
        if a["message_status"] == T.points3d_t.MESSAGE_OVERLOADED:
            overloaded += 1
            check(a["n"] == 0 and "queue is full" in a["detail"],
                  f"{ch}: an overloaded answer with {a['n']} points")
            continue
        check(a["message_status"] == 0, f"{ch} seq {a['seq']}: message_status "
              f"{a['message_status']} ({a['detail']})")
        check(np.array_equal(a["point_id"], s["pid"]), f"{ch}: point ids not echoed in order")
        worst = max(worst, compare_with_oracle(a, s["ref"], f"{ch} seq {a['seq']}"))
        latencies.append(a["latency_us"])
        ok += 1

    gaps = dict(zip(st.channel, st.channel_gaps))
    note(f"{what}: answered {len(answers)} of {sent} ({ok} with points, {overloaded} overloaded, "
         f"{len(junk_seqs) + noise_answers} garbage malformed); optrid: received {st.received}, "
         f"published {st.published}, kernel drops {st.kernel_drops} (buffer "
         f"{st.receive_buffer_bytes} bytes), gaps {gaps}; worst 3-D difference {worst:.3g}")
    drops = [(s.utime, s.kernel_drops) for s in bus.statuses_of() if s.kernel_drops > 0]
    if drops:
        first = min(drops)
        note(f"kernel drops first seen in the status of utime {first[0]} "
             f"({(first[0] - t_start_us) / 1e6:.2f} s after the first message, "
             f"{elapsed:.2f} s of sending)")
    if latencies:
        note(f"latency of answers with points: p50 {np.percentile(latencies, 50) / 1e3:.2f} ms, "
             f"p99 {np.percentile(latencies, 99) / 1e3:.2f} ms")
    check(st.receive_buffer_bytes > 0 and st.kernel_drops >= 0,
          f"the status has no receive socket (buffer {st.receive_buffer_bytes}, "
          f"drops {st.kernel_drops})")
    check(st.kernel_drops == 0, f"the kernel dropped {st.kernel_drops} datagrams on optrid's socket")
    check(st.received == sent, f"optrid received {st.received} of {sent} messages")
    check(st.published + st.publish_errors == sent and st.publish_errors == 0,
          f"optrid published {st.published} answers, {st.publish_errors} failed, for {sent}")
    for ch, seqs in per_channel.items():
        check(len(seqs) == n_ticks, f"{ch}: {len(seqs)} of {n_ticks} answered")
        check(gaps.get(ch) == 0, f"{ch}: {gaps.get(ch)} sequence gaps")
    check(len(junk_seqs) == junk_seq and noise_answers == noise,
          f"garbage: {len(junk_seqs)} of {junk_seq} truncated and {noise_answers} of {noise} "
          f"noise messages answered")
    check(st.overloaded == overloaded, f"{st.overloaded} overloaded in the status, {overloaded} seen")
    check(st.points_ok + st.points_flagged + st.points_failed == st.points,
          "point counts do not add up")
    check(ok >= 1, "no answer with points")
    return daemon


def case_load(args):
    """The default start under load answers every message (run_load)."""
    d = run_load(args)
    log = d.log()
    check("receive buffer: asked 8 MiB" in log and "recv_buf_size added" in log,
          f"optrid did not say what socket buffer it asked for:\n{log}")


def case_load_stock_buffer(args):
    """The same load where the kernel caps the socket buffer as a stock
    Debian does (net.core.rmem_max = 212992): the test cannot change the
    host's cap, so optrid is given recv_buf_size=212992, which is exactly
    what a stock kernel grants optrid's own request (SO_RCVBUF 425984: six
    64 KB datagrams, and optrid's own answers arrive on the same socket as
    the rigs' messages).  A tick's four messages at the same instant, with
    answers, can overflow such a buffer before any reader runs, which is why
    optrid asks for more (case_load) and forces it past the cap where it may; here
    the rigs publish a quarter of a tick apart, and the socket must be read
    faster than it fills, with both cores busy: LCM's reader runs SCHED_FIFO."""
    url = DEFAULT_URL + "&recv_buf_size=212992"
    d = run_load(args, ("--lcm-url", url), what="a stock-sized socket buffer", stagger=True)
    check("LCM's reader (thread" in d.log() and "at SCHED_FIFO priority" in d.log(),
          f"optrid's log does not say that LCM's reader runs SCHED_FIFO:\n{d.log()}")
    check("granted 208 KiB" in d.log() or "granted 212992 bytes" in d.log(),
          f"optrid did not report the buffer the kernel granted:\n{d.log()}")


def case_malformed(args):
    """Broken traffic mixed into good: each broken message answered with
    its status, every good one exactly as the oracle says."""
    rig = make_rig("m", 4, ["strong", "barrel", "none", "rational"], 7)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    rng = random.Random(5)
    cams = (0, 1, 3)
    X = scene(60, 3)
    uv = keypoints(rig, cams, X, 0.4, 4)
    uv_nan = uv.copy()
    uv_nan[5, 0, 0] = np.nan
    uv_nan[9, 2, 1] = np.inf
    pid = np.arange(len(X))
    ref = oracle(rig, cams, uv)
    ref_nan = oracle(rig, cams, uv_nan)
    ch = "OPTRI_TRIPLETS_m"
    msgs, expect = [], {}
    for seq in range(1, 241):
        kind = seq % 10
        if kind in (0, 1):
            b, e = encode_triplets(seq, "m", cams, pid, uv), ("ok", ref)
        elif kind == 2:
            b, e = encode_triplets(seq, "m", cams, pid, uv_nan), ("ok", ref_nan)
        elif kind == 3:
            b = bytes(rng.getrandbits(8) for _ in range(rng.randint(0, 400)))
            e = ("noise", None)
        elif kind == 4:
            full = encode_triplets(seq, "m", cams, pid, uv)
            b, e = full[:rng.randint(40, len(full) - 1)], ("malformed", None)
        elif kind == 5:
            lie = rng.choice([len(pid) + 1, len(pid) - 1, -5, 2 ** 31 - 1, 900])
            b = encode_triplets(seq, "m", cams, pid, uv, num_points=lie)
            e = ("too_many" if lie > 1000 else "malformed", None)
        elif kind == 6:
            b, e = encode_triplets(seq, "nobody", cams, pid, uv), ("unknown_rig", None)
        elif kind == 7:
            bad = rng.choice([(0, 1, 4), (0, 0, 1), (-1, 2, 3), (0, 127, 1)])
            b, e = encode_triplets(seq, "m", bad, pid, uv), ("bad_camera", None)
        elif kind == 8:
            many = np.zeros((1001, 3, 2), np.float32)
            b = encode_triplets(seq, "m", cams, np.arange(1001), many)
            e = ("too_many", None)
        else:
            # An optri answer on an input channel: recognised and not
            # answered (answering answers could loop), counted as ignored.
            a = T.points3d_t()
            a.rig, a.num_points, a.detail = "x", 0, ""
            b, e = a.encode(), ("ignored", None)
        msgs.append((ch, b))
        expect[seq] = e
    n_answered = sum(1 for e in expect.values() if e[0] != "ignored")

    bus = Bus()
    daemon = Daemon(args, "optrid", config, "--max-points", "1000")
    pub = lcm.LCM(URL)
    bus.wait_first_status()
    # The ignored ones get no answer: publish them outside the window.
    answered = [(c, b) for (c, b), s in zip(msgs, sorted(expect)) if expect[s][0] != "ignored"]
    ignored = [(c, b) for (c, b), s in zip(msgs, sorted(expect)) if expect[s][0] == "ignored"]
    publish_windowed(pub, bus, answered)
    for c, b in ignored:
        pub.publish(c, b)
    bus.wait(lambda x: x.statuses and T.daemon_status_t.decode(x.statuses[-1][1]).ignored
             >= len(ignored), 60, "the ignored messages to be counted")
    rc = daemon.stop()
    st = bus.final_status()[0]
    bus.close()
    check(rc == 0, f"optrid exited {rc}:\n{daemon.log()}")

    got = [decode_points(b) for _, b in bus.answers]
    check(len(got) == n_answered, f"{len(got)} answers to {n_answered} answerable messages")
    by_seq = {}
    zero_seq = 0
    M = T.points3d_t
    names = {"malformed": M.MESSAGE_MALFORMED, "noise": M.MESSAGE_MALFORMED,
             "unknown_rig": M.MESSAGE_UNKNOWN_RIG, "bad_camera": M.MESSAGE_BAD_CAMERA,
             "too_many": M.MESSAGE_TOO_MANY_POINTS, "ok": M.MESSAGE_OK}
    for a in got:
        if a["seq"] == 0:
            zero_seq += 1
            check(a["message_status"] == M.MESSAGE_MALFORMED and a["n"] == 0 and a["rig"] == "",
                  f"an undecodable message answered {a['message_status']} with rig {a['rig']!r}")
            continue
        check(a["seq"] not in by_seq, f"seq {a['seq']} answered twice")
        by_seq[a["seq"]] = a
        kind, ref_ = expect[a["seq"]]
        check(a["message_status"] == names[kind],
              f"seq {a['seq']} ({kind}): message_status {a['message_status']} ({a['detail']})")
        if kind == "ok":
            compare_with_oracle(a, ref_, f"seq {a['seq']}")
            check(np.array_equal(a["point_id"], pid), "point ids")
        else:
            check(a["n"] == 0 and a["detail"], f"seq {a['seq']} ({kind}): points or no reason")
    nan_ans = [a for a in by_seq.values() if expect[a["seq"]][1] is ref_nan]
    check(nan_ans and all(a["status"][5] == M.STATUS_ERR_NONFINITE
                          and a["status"][9] == M.STATUS_ERR_NONFINITE for a in nan_ans),
          "NaN/Inf keypoints not flagged")
    # Answers with seq 0 are those to random bytes (no fingerprint, so no
    # header); every truncation here keeps the header.
    seqless = sum(1 for k, _ in expect.values() if k == "noise")
    check(zero_seq == seqless, f"{zero_seq} answers without a seq, expected {seqless}")
    check(st.received == n_answered and st.published == n_answered,
          f"status: received {st.received}, published {st.published}")
    check(st.ignored == len(ignored), f"status: ignored {st.ignored}, sent {len(ignored)}")
    counts = {k: sum(1 for a in got if a["message_status"] == v) for k, v in
              (("malformed", M.MESSAGE_MALFORMED), ("unknown", M.MESSAGE_UNKNOWN_RIG),
               ("camera", M.MESSAGE_BAD_CAMERA), ("many", M.MESSAGE_TOO_MANY_POINTS))}
    check((st.malformed, st.unknown_rig, st.bad_camera, st.too_many_points)
          == (counts["malformed"], counts["unknown"], counts["camera"], counts["many"]),
          f"status counters {st.malformed, st.unknown_rig, st.bad_camera, st.too_many_points} "
          f"vs answers {counts}")
    note(f"{len(got)} answers: {counts}, {zero_seq} without a seq")


def case_calibration(args):
    """A live calibration update takes effect exactly at a message boundary,
    and the answers carry its version; a bad update is refused as a whole."""
    rig = make_rig("live", 4, ["barrel", "none", "strong", "none"], 21)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    moved = dict(rig, cameras=[dict(c) for c in rig["cameras"]])
    moved["cameras"][1]["t"] = moved["cameras"][1]["t"] + moved["cameras"][1]["R"] @ [0.4, 0, 0]
    cams = (0, 1, 2)
    X = scene(50, 22)
    pid = np.arange(50)
    uv_old = keypoints(rig, cams, X, 0.0, 0)
    uv_new = keypoints(moved, cams, X, 0.0, 0)
    bad = rig_message(moved, 3)
    m = T.rig_calibration_t.decode(bad)
    R = [list(r) for r in m.cameras[2].R]
    R[0][1] = 0.25  # not a rotation
    m.cameras[2].R = R
    bad = m.encode()
    other = make_rig("added", 3, ["none"], 23)
    uv_other = keypoints(other, (2, 0, 1), X, 0.0, 0)

    bus = Bus()
    daemon = Daemon(args, "optrid", config)
    pub = lcm.LCM(URL)
    bus.wait_first_status()
    ch = "OPTRI_TRIPLETS_live"
    publish_windowed(pub, bus, [(ch, encode_triplets(s, "live", cams, pid, uv_old))
                                for s in range(1, 31)], window=8)
    # The update travels on another channel of the same socket, then new
    # keypoints follow at once: no answer may mix the two.
    pub.publish("OPTRI_CALIBRATION", rig_message(moved, 2))
    publish_windowed(pub, bus, [(ch, encode_triplets(s, "live", cams, pid, uv_new))
                                for s in range(31, 61)], window=8)
    pub.publish("OPTRI_CALIBRATION", bad)
    publish_windowed(pub, bus, [(ch, encode_triplets(s, "live", cams, pid, uv_new))
                                for s in range(61, 71)], window=8)
    pub.publish("OPTRI_CALIBRATION", rig_message(other, 5))
    publish_windowed(pub, bus, [("OPTRI_TRIPLETS_added",
                                 encode_triplets(71, "added", (2, 0, 1), pid, uv_other))])
    # The version rules: a repeat of version 2 is taken (nothing changes);
    # version 2 with the old geometry, and version 1, are refused by name;
    # the answers stay those of version 2's geometry.
    for k, update in enumerate((rig_message(moved, 2), rig_message(rig, 2), rig_message(moved, 1))):
        pub.publish("OPTRI_CALIBRATION", update)
        publish_windowed(pub, bus, [(ch, encode_triplets(72 + k, "live", cams, pid, uv_new))])
    rc = daemon.stop()
    st = bus.final_status()[0]
    bus.close()
    check(rc == 0, f"optrid exited {rc}:\n{daemon.log()}")
    got = [decode_points(b) for _, b in bus.answers]
    check(sorted(a["seq"] for a in got) == list(range(1, 75)), "not every seq answered once")
    for a in got:
        want = 1 if a["seq"] <= 30 else (2 if a["seq"] <= 70 or a["seq"] >= 72 else 5)
        check(a["message_status"] == 0, f"seq {a['seq']}: {a['detail']}")
        check(a["version"] == want, f"seq {a['seq']}: version {a['version']}, expected {want}")
        # The keypoints are exact for one calibration only: the scene comes
        # back only if that one was used.
        d = np.linalg.norm(a["xyz"] - X, axis=1).max()
        check(d <= 1e-5, f"seq {a['seq']}: points {d:.3g} from the scene")
    check(st.calibration_updates == 3 and st.calibration_rejected == 3,
          f"updates {st.calibration_updates}, rejected {st.calibration_rejected}")
    log = daemon.log()
    check('camera "live_c2" (cameras[2])' in log and 'key "R"' in log,
          f"the bad rotation was not refused by name:\n{log}")
    check('rig "live": version 2 is in use with other cameras' in log,
          f"version 2 with other cameras was not refused by name:\n{log}")
    check('rig "live": version 1 is older than the version in use, 2' in st.calibration_error,
          f"calibration_error: {st.calibration_error}")
    check(dict(zip(st.rig, st.calibration_version)) == {"live": 2, "added": 5},
          f"versions {dict(zip(st.rig, st.calibration_version))}")
    note(f"74 answers, versions 1 -> 2 at seq 31; a repeat taken; refused: a bad rotation, "
         f"version 2 with other cameras, {st.calibration_error}")


def case_two_daemons(args):
    """Two daemons share four rigs by disjoint channel regexes: every
    message answered once, by the one that serves its rig."""
    rigs = [make_rig(f"f{i}", 3, ["barrel", "none"], 30 + i) for i in range(4)]
    config = os.path.join(args.work, "rigs.yaml")
    write(config, rig_yaml(rigs))
    bus = Bus()
    a = Daemon(args, "optrid_a", config, "--input", "OPTRI_TRIPLETS_(f0|f1)")
    b = Daemon(args, "optrid_b", config, "--input", "OPTRI_TRIPLETS_(f2|f3)")
    pub = lcm.LCM(URL)
    bus.wait_first_status(n_daemons=2)
    msgs, refs = [], {}
    for i, rig in enumerate(rigs):
        uv = keypoints(rig, (0, 1, 2), scene(100, 40 + i), 0.5, i)
        refs[i] = oracle(rig, (0, 1, 2), uv)
        for s in range(1, 51):
            msgs.append((f"OPTRI_TRIPLETS_f{i}", encode_triplets(s, f"f{i}", (0, 1, 2),
                                                                  np.arange(100), uv)))
    random.Random(3).shuffle(msgs)
    publish_windowed(pub, bus, msgs)
    time.sleep(0.3)  # a duplicate answer, if there were one, would arrive now
    rca, rcb = a.stop(), b.stop()
    finals = bus.final_status()
    bus.wait(lambda x: sum(T.daemon_status_t.decode(d).exiting for _, d in x.statuses) >= 2, 60,
             "both last statuses")
    bus.close()
    check(rca == 0 and rcb == 0, f"exit codes {rca}, {rcb}:\n{a.log()}\n{b.log()}")
    seen = {}
    for ch, raw in bus.answers:
        ans = decode_points(raw)
        key = (ch, ans["seq"])
        check(key not in seen, f"{key} answered twice")
        seen[key] = ans
        compare_with_oracle(ans, refs[int(ch[-1])], str(key))
    check(len(seen) == 200, f"{len(seen)} answers to 200 messages")
    finals = [s for s in bus.statuses_of() if s.exiting]
    by_regex = {s.input_regex: s for s in finals}
    sa, sb = by_regex["OPTRI_TRIPLETS_(f0|f1)"], by_regex["OPTRI_TRIPLETS_(f2|f3)"]
    check(set(sa.channel) == {"OPTRI_TRIPLETS_f0", "OPTRI_TRIPLETS_f1"}, f"A served {sa.channel}")
    check(set(sb.channel) == {"OPTRI_TRIPLETS_f2", "OPTRI_TRIPLETS_f3"}, f"B served {sb.channel}")
    check(sa.received == 100 and sb.received == 100 and sa.published == 100
          and sb.published == 100, f"A {sa.received}/{sa.published}, B {sb.received}/{sb.published}")
    check(sa.daemon != sb.daemon, "the daemons share an id")
    note(f"A ({sa.daemon}) answered {sa.published}, B ({sb.daemon}) answered {sb.published}")


def case_signals(args):
    """SIGTERM and SIGINT (both inherited ignored and blocked): stop
    receiving, finish every message received (the queue included), publish
    a last status, exit 0."""
    rig = make_rig("s", 3, ["barrel", "strong", "none"], 50)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    uv = keypoints(rig, (0, 1, 2), scene(2000, 51), 0.5, 52)
    ref = oracle(rig, (0, 1, 2), uv)
    for sig in (signal.SIGTERM, signal.SIGINT):
        bus = Bus()
        d = Daemon(args, f"optrid_{sig.name}", config, "--queue", "1000")
        pub = lcm.LCM(URL)
        bus.wait_first_status()
        ids = {s.daemon for s in bus.statuses_of()}
        # Faster than optrid can triangulate (2 ms apart, ~5 ms of work
        # each): a queue builds up, and the signal comes while it is full.
        for q in range(1, 41):
            pub.publish("OPTRI_TRIPLETS_s", encode_triplets(q, "s", (0, 1, 2), np.arange(2000), uv))
            time.sleep(0.002)
        time.sleep(0.02)
        before = bus.count()
        t = time.monotonic()
        rc = d.stop(sig)
        took = time.monotonic() - t
        finals = [s for s in bus.final_status() if s.daemon in ids]
        time.sleep(0.2)
        bus.close()
        check(rc == 0, f"{sig.name}: exit code {rc}:\n{d.log()}")
        check(len(finals) == 1, f"{sig.name}: {len(finals)} last statuses")
        st = finals[0]
        got = [decode_points(b) for _, b in bus.answers]
        seqs = [a["seq"] for a in got]
        check(len(seqs) == len(set(seqs)), f"{sig.name}: a seq answered twice")
        check(st.received == st.published == len(got),
              f"{sig.name}: received {st.received}, published {st.published}, "
              f"{len(got)} answers seen")
        check(st.queue_depth == 0, f"{sig.name}: {st.queue_depth} left in the queue")
        check(st.received >= 10, f"{sig.name}: only {st.received} received")
        for a in got:
            check(a["message_status"] == 0, f"{sig.name} seq {a['seq']}: {a['detail']}")
            compare_with_oracle(a, ref, f"{sig.name} seq {a['seq']}")
        note(f"{sig.name}: exit 0 after {took:.2f} s; {len(got) - before} of {st.received} "
             f"answers came after the signal; last status exiting={st.exiting}")


def read_log(path):
    out = []
    log = lcm.EventLog(path, "r")
    for ev in log:
        out.append((ev.channel, bytes(ev.data)))
    log.close()
    return out


def run_offline(args, config, log, out, **kw):
    """optrid offline: the log `log` in, a fresh log `out` out; its run
    (stdout and stderr together, as text)."""
    if os.path.exists(out):
        os.remove(out)
    return subprocess.run([args.optrid, "--config", config, "--lcm-url", f"file://{log}?mode=r",
                           "--output-url", f"file://{out}?mode=w"], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=120, **kw)


def case_logs(args):
    """lcm-logger records a session; lcm-logplayer replayed into a live
    optrid, and optrid's file:// offline mode, give the same points (and
    the oracle's)."""
    rig = make_rig("g", 4, ["strong", "barrel", "none", "rational"], 60)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    session = os.path.join(args.work, "session.log")
    offline = os.path.join(args.work, "offline.log")
    for p in (session, offline):
        if os.path.exists(p):
            os.remove(p)
    logger = subprocess.Popen([args.lcm_logger, f"--lcm-url={URL}", "-c", "OPTRI_TRIPLETS.*",
                               "-f", session], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(1.0)  # the logger subscribes
    pub = lcm.LCM(URL)
    refs = {}
    for q in range(1, 41):
        cams = [(0, 1, 2), (3, 1, 0), (2, 3, 1)][q % 3]
        uv = keypoints(rig, cams, scene(400, 60 + q), 0.6, q)
        refs[q] = oracle(rig, cams, uv)
        pub.publish("OPTRI_TRIPLETS_g", encode_triplets(q, "g", cams, np.arange(400), uv))
        time.sleep(0.01)
    time.sleep(1.0)
    logger.send_signal(signal.SIGINT)
    logger.wait(timeout=30)
    recorded = read_log(session)
    check(len(recorded) >= 1, "lcm-logger recorded nothing")
    n = len(recorded)
    note(f"lcm-logger recorded {n} of 40 messages")

    # Live: lcm-logplayer into optrid.
    bus = Bus()
    d = Daemon(args, "optrid_live", config)
    bus.wait_first_status()
    player = subprocess.run([args.lcm_logplayer, f"--lcm-url={URL}", session],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    check(player.returncode == 0, f"lcm-logplayer failed: {player.stdout}")
    bus.wait(lambda b: len(b.answers) >= n, 120, f"{n} answers to the replayed log")
    rc = d.stop()
    bus.close()
    check(rc == 0, f"optrid exited {rc}:\n{d.log()}")
    live = {}
    for _, b in bus.answers:
        a = decode_points(b)
        check(a["seq"] not in live, f"seq {a['seq']} answered twice")
        live[a["seq"]] = a

    # Offline: the log in, another log out; the daemon exits by itself.
    err = open(os.path.join(args.work, "optrid_offline.stderr"), "w")
    t = time.monotonic()
    p = subprocess.run([args.optrid, "--config", config, "--lcm-url",
                        f"file://{session}?mode=r", "--output-url", f"file://{offline}?mode=w"],
                       stdout=err, stderr=err, timeout=300, preexec_fn=hostile_signals)
    err.close()
    check(p.returncode == 0, f"offline optrid exited {p.returncode}")
    events = read_log(offline)
    off = {}
    statuses = []
    for ch, b in events:
        if ch == "OPTRI_STATUS":
            statuses.append(T.daemon_status_t.decode(b))
            continue
        a = decode_points(b)
        off[a["seq"]] = a
    check(statuses and statuses[-1].exiting == 1, "no last status in the offline output")
    check(statuses[-1].received == n and statuses[-1].published == n,
          f"offline status: received {statuses[-1].received}, published {statuses[-1].published}")
    check(sorted(off) == sorted(live) and len(off) == n,
          f"offline answered {len(off)}, live {len(live)}, recorded {n}")
    for q in off:
        a, b = off[q], live[q]
        check(np.array_equal(a["xyz"], b["xyz"], equal_nan=True)
              and np.array_equal(a["err"], b["err"], equal_nan=True)
              and np.array_equal(a["status"], b["status"]),
              f"seq {q}: offline and live answers differ")
        compare_with_oracle(a, refs[q], f"seq {q}")
    note(f"{n} messages: lcm-logplayer -> optrid and file:// offline ({time.monotonic() - t:.2f} s)"
         f" give identical points, equal to the oracle")

    # An empty log is an input with nothing to answer: exit 0, a last status.
    empty, empty_out = os.path.join(args.work, "empty.log"), os.path.join(args.work, "empty_out.log")
    write(empty, "")
    p = run_offline(args, config, empty, empty_out)
    check(p.returncode == 0, f"empty log: exit {p.returncode}: {p.stdout}")
    ev = read_log(empty_out)
    check(len(ev) == 1 and ev[0][0] == "OPTRI_STATUS"
          and T.daemon_status_t.decode(ev[0][1]).exiting == 1,
          f"empty log: the output holds {[c for c, _ in ev]}")


def case_replay(args):
    """optri-replay on a user's track file (the CLI's format, with a comment,
    a blank line, commas, and a line that is not a track): every track gets
    a CSV row in order, the bad one as non_finite, the others at the scene
    points; --points splits the file into messages."""
    check(args.replay, "--replay BIN is needed")
    rig = make_rig("u", 3, ["barrel", "none", "strong"], 70)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    X = scene(25, 71)
    uv = keypoints(rig, (2, 0, 1), X, 0.0, 0)
    lines = ["# a track file in the format of `optri triangulate`", ""]
    for i, p in enumerate(uv.reshape(-1, 6).astype(float)):
        sep = ", " if i % 2 else " "
        lines.append(sep.join(repr(float(v)) for v in p))
    bad_line = 7  # 1-based line number in the file
    lines.insert(bad_line - 1, "1 2 3 4 5")  # five numbers: not a track
    tracks = os.path.join(args.work, "tracks.txt")
    write(tracks, "\n".join(lines) + "\n")
    csv = os.path.join(args.work, "points.csv")
    ply = os.path.join(args.work, "points.ply")
    d = Daemon(args, "optrid", config)
    r = subprocess.run([args.replay, "--lcm-url", URL, "--rig", "u", "--tracks", f"2,0,1={tracks}",
                        "--points", "10", "--csv", csv, "--ply", ply, "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    rc = d.stop()
    note(r.stdout.strip())
    check(r.returncode == 0, f"optri-replay exited {r.returncode}: {r.stdout}")
    check(rc == 0, f"optrid exited {rc}:\n{d.log()}")
    check("messages: 3 sent, 3 answered (ok 3)" in r.stdout, "26 tracks in messages of 10: 3")
    check(f"lines are not tracks" in r.stdout and f"line {bad_line}" in r.stdout,
          "the bad line was not reported")
    with open(csv) as f:
        rows = [line.rstrip("\n").split(",") for line in f][1:]
    check(len(rows) == 26, f"{len(rows)} CSV rows for 26 tracks")
    k = 0
    for row in rows:
        if int(row[1]) == bad_line:
            check(row[6] == "non_finite", f"the bad line is {row[6]}")
            continue
        Xr = np.array([float(v) for v in row[2:5]])
        check(row[6] == "ok" and np.linalg.norm(Xr - X[k]) <= 1e-5,
              f"line {row[1]}: {row[6]}, {np.linalg.norm(Xr - X[k]):.3g} from the scene point")
        k += 1
    check(k == 25, f"{k} good rows")
    with open(ply) as f:
        head = f.read().split("end_header")[0]
    check("element vertex 25" in head, "the PLY does not hold the 25 points")


def case_startup(args):
    """What optrid refuses before it serves: a bad calibration file (named
    down to the key, exit 2, and nothing published: a subscriber to every
    channel hears nothing), usage errors, an --output its own --input
    matches; and --help lists every option with its default."""
    rig = make_rig("b", 3, ["barrel"], 80)
    good = os.path.join(args.work, "good.yaml")
    write(good, rig_yaml([rig]))
    bad = os.path.join(args.work, "bad.yaml")
    text = rig_yaml([rig]).replace("          width: 1000\n", "          width: 1000\n          dist: [1]\n", 1)
    write(bad, text)
    heard = []
    lc = lcm.LCM(URL)
    lc.subscribe(".*", lambda ch, data: heard.append(ch)).set_queue_capacity(100000)
    cases = [
        ([args.optrid, "--config", bad, "--lcm-url", URL], 2,
         [bad, 'rig "b" (rigs[0])', 'camera "b_c0" (cameras[0])', 'key "dist"', "not a camera key"]),
        ([args.optrid, "--config", os.path.join(args.work, "missing.yaml"), "--lcm-url", URL], 2,
         ["missing.yaml", "cannot open"]),
        ([args.optrid, "--lcm-url", URL], 2, ["--config FILE is required", "Usage:"]),
        ([args.optrid, "--config", good, "--threads", "many"], 2, ["--threads", "Usage:"]),
        ([args.optrid, "--config", good, "--lcm-url", URL, "--output", "OPTRI_TRIPLETS_x"], 2,
         ["matches --input", "its own answers"]),
        ([args.optrid, "--config", good, "--lcm-url", "file:///nonexistent/in.log?mode=r",
          "--output-url", "file:///tmp/x.log?mode=w"], 2, ["/nonexistent/in.log"]),
        ([args.optrid, "--config", good, "--lcm-url", "file:///nonexistent/in.log?mode=r"], 2,
         ["give --output-url"]),
        ([args.optrid, "--config", good, "--lcm-url", URL, "--output", "OPTRI_CALIBRATION"], 2,
         ["--output OPTRI_CALIBRATION is the calibration channel"]),
        ([args.optrid, "--config", good, "--lcm-url", URL, "--output", "OPTRI_STATUS"], 2,
         ["--output OPTRI_STATUS is the status channel"]),
        ([args.optrid, "--config", good, "--lcm-url", URL, "--status-channel", "OPTRI_CALIBRATION"],
         2, ["--calibration-channel and --status-channel are both OPTRI_CALIBRATION"]),
    ]
    for name, text, fragments in (
            ("empty.yaml", "", ["is empty"]),
            ("blank.yaml", "\n   \n", ["only white space"]),
            ("garbage.yaml", "\x00\x13garbage", ["not a text file", "offset 0"]),
            ("wide.yaml", rig_yaml([rig]).replace("width: 1000", "width: 1000000000000", 1),
             ["the integer 1000000000000 is outside"]),
            ("v63.yaml", rig_yaml([rig]).replace("version: 1", "version: 9223372036854775808", 1),
             ["the integer 9223372036854775808 is outside"]),
            ("v23.yaml", rig_yaml([rig]).replace("version: 1", "version: 1e23", 1),
             ['key "version"']),
            ("vneg.yaml", rig_yaml([rig]).replace("version: 1", "version: -1", 1),
             ["version -1 is negative"])):
        path = os.path.join(args.work, name)
        write(path, text)
        check(text == "" or text != rig_yaml([rig]), f"{name}: the replacement did not apply")
        cases.append(([args.optrid, "--config", path, "--lcm-url", URL], 2, [path] + fragments))
    for cmd, want_rc, fragments in cases:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=60, preexec_fn=hostile_signals)
        check(p.returncode == want_rc, f"{cmd[1:]}: exit {p.returncode}, expected {want_rc}:\n{p.stdout}")
        for f in fragments:
            check(f in p.stdout, f"{cmd[1:]}: the message lacks {f!r}:\n{p.stdout}")
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        lc.handle_timeout(50)
    check(not heard, f"optrid published on {sorted(set(heard))} although it refused to start")
    h = subprocess.run([args.optrid, "--help"], stdout=subprocess.PIPE, text=True, timeout=60)
    check(h.returncode == 0, "--help failed")
    for opt, default in (("--input", "OPTRI_(TRIPLETS|TRACKS).*"), ("--calibration-channel", "OPTRI_CALIBRATION"),
                         ("--status-channel", "OPTRI_STATUS"), ("--queue", "64"),
                         ("--max-points", "100000"), ("--max-error", "off"), ("--threads", ""),
                         ("--lcm-url", ""), ("--output-url", ""), ("--output", "")):
        line = [l for l in h.stdout.splitlines() if l.strip().startswith(opt + " ")]
        check(line, f"--help does not list {opt}")
        check(default in h.stdout, f"--help does not give the default {default!r} of {opt}")
    c = subprocess.run([args.optrid, "--config", good, "--check"], stdout=subprocess.PIPE, text=True)
    check(c.returncode == 0 and 'rig "b", version 1, 3 cameras' in c.stdout,
          f"--check: {c.returncode} {c.stdout}")
    note(f"{len(cases)} refusals with exit 2 and nothing published; --help and --check fine")


def one_rig(args, name, lenses, seed, n_points):
    """A three-camera rig in rig.yaml, keypoints of n_points scene points
    in cameras (0, 1, 2) with 0.3 px of noise, and the oracle's answer."""
    rig = make_rig(name, 3, lenses, seed)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    uv = keypoints(rig, (0, 1, 2), scene(n_points, seed + 1), 0.3, seed + 2)
    return rig, config, uv, oracle(rig, (0, 1, 2), uv)


def final_of(bus, ids):
    """The one last status (exiting = 1) of the daemons with these ids."""
    bus.wait(lambda b: any(T.daemon_status_t.decode(d).exiting
                           and T.daemon_status_t.decode(d).daemon in ids for _, d in b.statuses),
             60, "the last status (exiting = 1)")
    finals = [s for s in bus.statuses_of() if s.exiting and s.daemon in ids]
    check(len(finals) == 1, f"{len(finals)} last statuses")
    return finals[0]


def case_bursts(args):
    """Bursts lose nothing: 1,500 small messages published as fast as one
    process can (a few tens of ms), then SIGTERM at once; and 1,300 at once
    with the default --queue and no signal (more than LCM's own default
    queue of 1,000 held).  Each message gets exactly one answer, with
    points (equal to the oracle's) or MESSAGE_OVERLOADED; optrid received
    every one, the kernel dropped none, and no sequence gap is seen."""
    rig, config, uv, ref = one_rig(args, "k", ["none", "barrel", "none"], 90, 8)
    msgs = [encode_triplets(q, "k", (0, 1, 2), np.arange(8), uv) for q in range(1, 1501)]
    for label, n, signalled in (("burst then SIGTERM", 1500, True),
                                ("burst, no signal", 1300, False)):
        bus = Bus()
        d = Daemon(args, "optrid_" + label.split(",")[0].replace(" ", "_"), config)
        pub = lcm.LCM(URL)
        bus.wait_first_status()
        ids = {s.daemon for s in bus.statuses_of()}
        t = time.monotonic()
        for m in msgs[:n]:
            pub.publish("OPTRI_TRIPLETS_k", m)
        took = time.monotonic() - t
        if not signalled:
            bus.wait(lambda b: len(b.answers) >= n, 120, f"{n} answers")
        before = bus.count()
        rc = d.stop()
        st = final_of(bus, ids)
        time.sleep(0.3)  # a duplicate, if there were one, would arrive now
        bus.close()
        check(rc == 0, f"{label}: optrid exited {rc}:\n{d.log()}")
        got = [decode_points(b) for _, b in bus.answers]
        seqs = sorted(a["seq"] for a in got)
        check(seqs == list(range(1, n + 1)),
              f"{label}: {len(set(seqs))} distinct of {n} messages answered, {len(seqs)} answers")
        overloaded = 0
        for a in got:
            if a["message_status"] == T.points3d_t.MESSAGE_OVERLOADED:
                overloaded += 1
                continue
            check(a["message_status"] == 0, f"{label} seq {a['seq']}: {a['detail']}")
            compare_with_oracle(a, ref, f"{label} seq {a['seq']}")
        check(st.received == n and st.published == n,
              f"{label}: received {st.received}, published {st.published} of {n}")
        check(st.kernel_drops == 0, f"{label}: the kernel dropped {st.kernel_drops}")
        gaps = dict(zip(st.channel, st.channel_gaps))
        check(gaps.get("OPTRI_TRIPLETS_k") == 0, f"{label}: gaps {gaps}")
        note(f"{label}: {n} messages published in {took * 1e3:.0f} ms; all answered "
             f"({overloaded} overloaded), {n - before if signalled else 0} after the signal")


def case_kernel_drops(args):
    """What the kernel drops is counted, including the datagrams after a
    publisher's last message, which no sequence gap can show: optrid is
    stopped (SIGSTOP) with a small socket buffer of its own choosing while
    600 messages arrive, then continued.  Every message is either answered
    or counted in kernel_drops, exactly."""
    rig, config, uv, ref = one_rig(args, "d", ["none"], 95, 40)
    bus = Bus()
    d = Daemon(args, "optrid", config, "--lcm-url", DEFAULT_URL + "&recv_buf_size=65536")
    pub = lcm.LCM(URL)
    bus.wait_first_status()
    ids = {s.daemon for s in bus.statuses_of()}
    n = 600
    d.proc.send_signal(signal.SIGSTOP)
    time.sleep(0.2)
    for q in range(1, n + 1):
        pub.publish("OPTRI_TRIPLETS_d", encode_triplets(q, "d", (0, 1, 2), np.arange(40), uv))
    time.sleep(0.2)
    d.proc.send_signal(signal.SIGCONT)
    time.sleep(1.0)
    rc = d.stop()
    st = final_of(bus, ids)
    bus.close()
    check(rc == 0, f"optrid exited {rc}:\n{d.log()}")
    got = [decode_points(b) for _, b in bus.answers]
    for a in got:
        check(a["message_status"] == 0, f"seq {a['seq']}: {a['detail']}")
        compare_with_oracle(a, ref, f"seq {a['seq']}")
    seqs = sorted(a["seq"] for a in got)
    check(len(seqs) == len(set(seqs)), "a message answered twice")
    check(st.received == len(got), f"received {st.received}, {len(got)} answers")
    check(0 < st.kernel_drops and st.received + st.kernel_drops == n,
          f"received {st.received} + kernel drops {st.kernel_drops} != {n} sent")
    gaps = dict(zip(st.channel, st.channel_gaps)).get("OPTRI_TRIPLETS_d")
    after_last = n - max(seqs)
    check(gaps == n - len(seqs) - after_last and gaps >= 0,
          f"gaps {gaps}, expected {n - len(seqs) - after_last}")
    check(f"the kernel dropped {st.kernel_drops} datagrams" in d.log(),
          f"the exit summary does not give the drops:\n{d.log()}")
    note(f"{n} sent while stopped: {st.received} answered, {st.kernel_drops} dropped by the "
         f"kernel ({gaps} of them seen as gaps, {after_last} after the last one answered)")


def write_event_log(path, events):
    if os.path.exists(path):
        os.remove(path)
    log = lcm.EventLog(path, "w", overwrite=True)
    for utime, channel, data in events:
        log.write_event(utime, channel, data)
    log.close()


def sha(path):
    import hashlib
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def case_log_safety(args):
    """An offline run never writes over what it reads: an --output-url that
    is the input log spelled differently (relative path, symlink, hard
    link) or the --config file is refused with exit 2, as is an output log
    without mode=w|a; the files are unchanged."""
    rig = make_rig("w", 3, ["none"], 98)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    uv = keypoints(rig, (0, 1, 2), scene(30, 99), 0.3, 100)
    log = os.path.join(args.work, "in.log")
    write_event_log(log, [(1000 * q, "OPTRI_TRIPLETS_w",
                           encode_triplets(q, "w", (0, 1, 2), np.arange(30), uv))
                          for q in range(1, 21)])
    link, hard = os.path.join(args.work, "link.log"), os.path.join(args.work, "hard.log")
    for p in (link, hard):
        if os.path.lexists(p):
            os.remove(p)
    os.symlink("in.log", link)
    os.link(log, hard)
    before, before_cfg = sha(log), sha(config)
    outs = [("file://in.log?mode=w", "same file as the input log"),
            (f"file://{link}?mode=w", "same file as the input log"),
            (f"file://{hard}?mode=a", "same file as the input log"),
            (f"file://./{os.path.basename(config)}?mode=w", "same file as the --config file"),
            (f"file://{os.path.join(args.work, 'new.log')}", "written with mode=w or mode=a")]
    for out, want in outs:
        p = subprocess.run([args.optrid, "--config", config, "--lcm-url", f"file://{log}?mode=r",
                            "--output-url", out], cwd=args.work, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=60)
        check(p.returncode == 2, f"--output-url {out}: exit {p.returncode}:\n{p.stdout}")
        check(want in p.stdout, f"--output-url {out}: the message lacks {want!r}:\n{p.stdout}")
        check(sha(log) == before and sha(config) == before_cfg, f"--output-url {out} changed a file")
    check(not os.path.exists(os.path.join(args.work, "new.log")), "new.log was created")
    check(len(read_log(log)) == 20, "the input log lost events")
    note(f"{len(outs)} outputs refused with exit 2; the input log and the config unchanged")


def case_damaged_logs(args):
    """A log cut mid-event, one with a bad sync word in the middle, and one
    with a huge length field: optrid answers every event it can read (each
    equal to the oracle), says where the damage is (byte offset, events
    before it, where it resumed), puts it in the last status, and exits 3."""
    rig, config, uv, ref = one_rig(args, "v", ["barrel", "none"], 101, 30)
    good = os.path.join(args.work, "good.log")
    write_event_log(good, [(1000 * q, "OPTRI_TRIPLETS_v",
                            encode_triplets(q, "v", (0, 1, 2), np.arange(30), uv))
                           for q in range(1, 201)])
    raw = open(good, "rb").read()
    starts = [i for i in range(len(raw) - 3) if raw[i:i + 4] == b"\xed\xa1\xda\x01"]
    check(len(starts) == 200, f"{len(starts)} sync words in a 200-event log")
    ev_len = starts[1] - starts[0]
    bad_sync = bytearray(raw)
    bad_sync[starts[99]:starts[99] + 4] = b"\x00\x00\x00\x00"
    huge = bytearray(raw)
    # Header: sync (4), event number (8), utime (8), channel length (4),
    # data length (4): the data length of event 133 becomes 2^31 - 1.
    huge[starts[133] + 24:starts[133] + 28] = struct.pack(">i", 2 ** 31 - 1)
    damaged = {
        "cut mid-event": (raw[:starts[150] + ev_len // 2], set(range(1, 151)), starts[150]),
        "bad sync word": (bytes(bad_sync), set(range(1, 201)) - {100}, starts[99]),
        "huge length": (bytes(huge), set(range(1, 201)) - {134}, starts[133]),
    }
    for label, (data, want, offset) in damaged.items():
        path = os.path.join(args.work, label.replace(" ", "_") + ".log")
        out = path + ".out"
        with open(path, "wb") as f:
            f.write(data)
        p = run_offline(args, config, path, out)
        check(p.returncode == 3, f"{label}: exit {p.returncode}, expected 3:\n{p.stdout}")
        check(f"damaged at byte {offset} " in p.stdout,
              f"{label}: the message does not name byte {offset}:\n{p.stdout}")
        events = read_log(out)
        answers = [decode_points(b) for ch, b in events if ch != "OPTRI_STATUS"]
        statuses = [T.daemon_status_t.decode(b) for ch, b in events if ch == "OPTRI_STATUS"]
        seqs = sorted(a["seq"] for a in answers)
        check(set(seqs) == want and len(seqs) == len(want),
              f"{label}: answered {len(seqs)} events, expected {len(want)}; missing "
              f"{sorted(want - set(seqs))[:5]}, extra {sorted(set(seqs) - want)[:5]}")
        for a in answers:
            compare_with_oracle(a, ref, f"{label} seq {a['seq']}")
        check(statuses and statuses[-1].exiting and str(offset) in statuses[-1].input_error,
              f"{label}: the last status's input_error is "
              f"{statuses[-1].input_error if statuses else None!r}")
        note(f"{label}: exit 3, {len(seqs)} answered; {p.stdout.strip().splitlines()[-1][:160]}")


def case_overlapping_daemons(args):
    """Two daemons whose --input regexes overlap both answer the shared
    channel; each notices the other from its statuses, warns on stderr
    naming both daemons and the channel, and lists the overlap in its
    status; every answer names the daemon that sent it.  When one exits,
    the other's overlap clears."""
    rig, config, uv, ref = one_rig(args, "o", ["none"], 104, 20)
    bus = Bus()
    a = Daemon(args, "optrid_a", config, "--input", "OPTRI_TRIPLETS_o.*")
    b = Daemon(args, "optrid_b", config, "--input", "OPTRI_TRIPLETS_(o1|o2)")
    pub = lcm.LCM(URL)
    bus.wait_first_status(n_daemons=2)
    for q in range(1, 21):
        for ch in ("OPTRI_TRIPLETS_o1", "OPTRI_TRIPLETS_o3"):
            pub.publish(ch, encode_triplets(q, "o", (0, 1, 2), np.arange(20), uv))
        time.sleep(0.02)
    bus.wait(lambda x: len(x.answers) >= 60, 60, "60 answers")
    ids = {}
    for s in bus.statuses_of():
        ids[s.input_regex] = s.daemon
    ida, idb = ids["OPTRI_TRIPLETS_o.*"], ids["OPTRI_TRIPLETS_(o1|o2)"]
    # Both see each other once each has published a status after the traffic.
    def decoded(x):  # under the bus's lock, as wait() calls it
        return [T.daemon_status_t.decode(d) for _, d in x.statuses]
    bus.wait(lambda x: all(any(s.daemon == i and s.num_overlaps >= 1
                               for s in decoded(x)) for i in (ida, idb)), 30,
             "both daemons to flag the overlap")
    sa = [s for s in bus.statuses_of(ida) if s.num_overlaps][-1]
    sb = [s for s in bus.statuses_of(idb) if s.num_overlaps][-1]
    check(list(zip(sa.overlap_daemon, sa.overlap_channel)) == [(idb, "OPTRI_TRIPLETS_o1")],
          f"A's overlaps {list(zip(sa.overlap_daemon, sa.overlap_channel))}")
    check(list(zip(sb.overlap_daemon, sb.overlap_channel)) == [(ida, "OPTRI_TRIPLETS_o1")],
          f"B's overlaps {list(zip(sb.overlap_daemon, sb.overlap_channel))}")
    by = {}
    for ch, raw in bus.answers:
        ans = decode_points(raw)
        by.setdefault((ch, ans["seq"]), []).append(ans["daemon"])
        compare_with_oracle(ans, ref, f"{ch} seq {ans['seq']}")
    for q in range(1, 21):
        check(sorted(by.get(("OPTRI_POINTS_o1", q), [])) == sorted([ida, idb]),
              f"o1 seq {q} answered by {by.get(('OPTRI_POINTS_o1', q))}")
        check(by.get(("OPTRI_POINTS_o3", q)) == [ida], f"o3 seq {q} answered by "
              f"{by.get(('OPTRI_POINTS_o3', q))}")
    rcb = b.stop()
    t = time.monotonic()
    left = time.time() * 1e6
    bus.wait(lambda x: any(s.daemon == ida and s.num_overlaps == 0 and s.utime > left
                           for s in decoded(x)), 30, "A's overlap to clear")
    rca = a.stop()
    bus.close()
    check(rca == 0 and rcb == 0, f"exit codes {rca}, {rcb}")
    for log, me, other in ((a.log(), ida, idb), (b.log(), idb, ida)):
        check(f"warning" in log and other in log and "OPTRI_TRIPLETS_o1" in log,
              f"{me}'s log does not warn about {other} on OPTRI_TRIPLETS_o1:\n{log}")
    note(f"{ida} and {idb} both answered OPTRI_TRIPLETS_o1 and said so; A's overlap cleared "
         f"{time.monotonic() - t:.1f} s after B left")


def case_many_channels(args):
    """More channels than the status lists (1,024): the rest are lumped into
    "(other channels)", which has no gap count (-1) however their seqs
    differ, while a named channel's real gap is counted."""
    rig = make_rig("m", 3, ["none"], 107)
    config = os.path.join(args.work, "rig.yaml")
    write(config, rig_yaml([rig]))
    uv = keypoints(rig, (0, 1, 2), scene(2, 108), 0.0, 0)
    bus = Bus()
    d = Daemon(args, "optrid", config)
    pub = lcm.LCM(URL)
    bus.wait_first_status()
    ids = {s.daemon for s in bus.statuses_of()}
    msgs = [("OPTRI_TRIPLETS_gap", encode_triplets(q, "m", (0, 1, 2), np.arange(2), uv))
            for q in (1, 2, 5)]
    for c in range(1100):
        seq = 1000000 * c + 7
        msgs.append((f"OPTRI_TRIPLETS_c{c}", encode_triplets(seq, "m", (0, 1, 2), np.arange(2), uv)))
        msgs.append((f"OPTRI_TRIPLETS_c{c}", encode_triplets(seq + 1, "m", (0, 1, 2),
                                                             np.arange(2), uv)))
    publish_windowed(pub, bus, msgs, window=64)
    rc = d.stop()
    st = final_of(bus, ids)
    bus.close()
    check(rc == 0, f"optrid exited {rc}")
    check(len(bus.answers) == len(msgs), f"{len(bus.answers)} answers to {len(msgs)}")
    gaps = dict(zip(st.channel, st.channel_gaps))
    check(gaps.get("OPTRI_TRIPLETS_gap") == 2, f"the named channel's gaps: {gaps.get('OPTRI_TRIPLETS_gap')}")
    check("(other channels)" in gaps and gaps["(other channels)"] == -1,
          f"(other channels) gaps: {gaps.get('(other channels)')}")
    named = [g for ch, g in gaps.items() if ch != "(other channels)"]
    check(all(g == 0 for ch, g in gaps.items() if ch.startswith("OPTRI_TRIPLETS_c")),
          "a lumped-free channel counts gaps")
    note(f"{len(st.channel)} status entries ({len(named)} named); (other channels) gaps -1, "
         f"the named gap counted 2")


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


def case_soak(args):
    """The soak of `make bench` (not a ctest case): --seconds (600) of 4 rigs
    x 30 Hz x 2000 points with garbage, a live calibration every 30 s, one
    SIGTERM and restart of the daemon half-way, and a second daemon that
    serves one rig's channel too from 60 % to 80 % of the run.  Prints what
    was sent, answered, lost as optrid counts it (sequence gaps and kernel
    drops), duplicates, RSS at the start and the end, and the p99 latency;
    fails when a message sent while a daemon ran is unanswered or answered
    twice by one daemon."""
    rigs = [make_rig(f"r{i}", 4 + i % 2, ["barrel", "none", "strong", "rational"], 100 + i)
            for i in range(4)]
    config = os.path.join(args.work, "rigs.yaml")
    write(config, rig_yaml(rigs))
    n_points, rate, seconds, pool = 2000, 30.0, args.seconds, 2
    tails = {}
    for i, rig in enumerate(rigs):
        for j in range(pool):
            uv = keypoints(rig, (0, 1, 2), scene(n_points, 1000 * i + j), 0.5, 7 * i + j)
            body = encode_triplets(0, rig["name"], (0, 1, 2), np.arange(n_points), uv)
            tails[(i, j)] = body[8 + 8 + 8:]
    junk_rng = random.Random(5)
    bus = Bus()
    pub = lcm.LCM(URL)
    a = Daemon(args, "optrid_a", config)
    bus.wait_first_status()
    runs = [dict(d=a, pid=a.proc.pid, rss0=rss_kb(a.proc.pid))]
    b = None
    sent = {}           # (channel, seq) -> send time
    down = set()        # (channel, seq) sent while no daemon served it
    versions = 1
    n_ticks = int(rate * seconds)
    t0 = time.monotonic()
    restart_at, b_on, b_off = n_ticks // 2, int(n_ticks * 0.6), int(n_ticks * 0.8)
    restarting = False
    junk = 0
    for k in range(n_ticks):
        target = t0 + k / rate
        now = time.monotonic()
        if now < target:
            time.sleep(target - now)
        if k == restart_at:
            restarting = True
            rc = a.stop()
            runs[-1]["rc"], runs[-1]["rss1"] = rc, runs[-1].get("rss_last", -1)
            a = Daemon(args, "optrid_a2", config)
            runs.append(dict(d=a, pid=a.proc.pid, rss0=-1))
        if restarting and any(s.daemon.endswith(f":{a.proc.pid}") for s in bus.statuses_of()[-8:]):
            restarting = False
            runs[-1]["rss0"] = rss_kb(a.proc.pid)
        if k == b_on:
            b = Daemon(args, "optrid_b", config, "--input", "OPTRI_TRIPLETS_r3")
        if k == b_off and b is not None:
            b_rc = b.stop()
        if k % int(rate * 30) == int(rate * 15):
            versions += 1
            pub.publish("OPTRI_CALIBRATION", rig_message(dict(rigs[0], version=versions), versions))
        for i in range(4):
            ch = f"OPTRI_TRIPLETS_r{i}"
            pub.publish(ch, fingerprint(T.keypoint_triplets_t) + struct.pack(">qq", 1000 * k, k)
                        + tails[(i, k % pool)])
            sent[(ch, k)] = time.monotonic()
            if restarting:
                down.add((ch, k))
        if k % 10 == 3:
            junk += 1
            pub.publish("OPTRI_TRIPLETS_junk",
                        bytes(junk_rng.getrandbits(8) for _ in range(junk_rng.randint(0, 200))))
        if k % int(rate * 10) == 0:
            runs[-1]["rss_last"] = rss_kb(a.proc.pid)
            note(f"{k / rate:5.0f} s: sent {len(sent)}, answered {bus.count()}, "
                 f"optrid RSS {runs[-1]['rss_last'] / 1024:.1f} MB")
    time.sleep(2.0)
    runs[-1]["rss1"] = rss_kb(a.proc.pid)
    runs[-1]["rc"] = a.stop()
    bus.wait(lambda x: sum(T.daemon_status_t.decode(d).exiting for _, d in x.statuses) >= 3, 60,
             "the last statuses")
    bus.close()
    finals = {s.daemon: s for s in bus.statuses_of() if s.exiting}
    answers, dup, lat = {}, 0, []
    by_daemon = {}
    for ch, raw in bus.answers:
        ans = decode_points(raw)
        if ch == "OPTRI_POINTS_junk":
            continue
        key = (ch.replace("POINTS", "TRIPLETS"), ans["seq"])
        seen = answers.setdefault(key, [])
        if ans["daemon"] in seen:
            dup += 1
        seen.append(ans["daemon"])
        by_daemon[ans["daemon"]] = by_daemon.get(ans["daemon"], 0) + 1
        if ans["message_status"] == 0:
            lat.append(ans["latency_us"])
    unanswered = [k for k in sent if k not in answers and k not in down]
    lost = sum(sum(g for g in s.channel_gaps if g > 0) + max(s.kernel_drops, 0)
               for s in finals.values())
    overlaps = any(s.num_overlaps for s in bus.statuses_of())
    answered = sum(1 for k in sent if k in answers)
    note(f"soak: {seconds:.0f} s, sent {len(sent)} messages + {junk} garbage; answered "
         f"{answered}; unanswered while a daemon ran {len(unanswered)}; "
         f"{len(down)} sent during the restart, before the new daemon's first status "
         f"({len([k for k in down if k in answers])} of them answered); lost upstream "
         f"(optrid's gaps + kernel drops) {lost}; duplicates {dup}")
    note(f"answers per daemon {by_daemon}; overlap flagged while B ran: {overlaps}")
    for r in runs:
        note(f"optrid pid {r['pid']}: RSS {r['rss0'] / 1024:.1f} MB at the start, "
             f"{r['rss1'] / 1024:.1f} MB at the end; exit {r.get('rc')}")
    if lat:
        note(f"latency: p50 {np.percentile(lat, 50) / 1e3:.1f} ms, p99 "
             f"{np.percentile(lat, 99) / 1e3:.1f} ms")
    check(not unanswered and dup == 0, f"{len(unanswered)} unanswered, {dup} duplicates")
    check(all(r.get("rc") == 0 for r in runs), "a daemon exited non-zero")


CASES = {
    "startup": case_startup,
    "replay": case_replay,
    "load": case_load,
    "load_stock_buffer": case_load_stock_buffer,
    "malformed": case_malformed,
    "calibration": case_calibration,
    "two_daemons": case_two_daemons,
    "signals": case_signals,
    "logs": case_logs,
    "bursts": case_bursts,
    "kernel_drops": case_kernel_drops,
    "log_safety": case_log_safety,
    "damaged_logs": case_damaged_logs,
    "overlapping_daemons": case_overlapping_daemons,
    "many_channels": case_many_channels,
    "soak": case_soak,  # make bench, not ctest
}


def inside(args):
    global np, cv2, optri, T, lcm
    assert_private_namespace()
    try:
        import cv2 as _cv2
        import lcm as _lcm
        import numpy as _np
        import optri as _optri
    except ImportError as e:
        print(f"FAIL: {e}: run the tests through `make test`, which makes the venv "
              "(bindings/python/requirements-test.txt, tests/optrid/requirements.txt)",
              file=sys.stderr)
        return 1
    np, cv2, optri, lcm = _np, _cv2, _optri, _lcm
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import lcmtypes_py
    T = lcmtypes_py.load(args.types)
    os.makedirs(args.work, exist_ok=True)
    check_codec()
    t = time.monotonic()
    try:
        CASES[args.case](args)
    except TestFailure as e:
        print(f"FAIL [{args.case}]: {e}", file=sys.stderr)
        return 1
    note(f"{args.case}: passed in {time.monotonic() - t:.1f} s")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--optrid", required=True)
    ap.add_argument("--types", required=True, help="lcm-gen's Python output directory")
    ap.add_argument("--work", required=True)
    ap.add_argument("--replay")
    ap.add_argument("--house")
    ap.add_argument("--seconds", type=float, default=600.0, help="the soak's length")
    ap.add_argument("--lcm-logger", default="lcm-logger")
    ap.add_argument("--lcm-logplayer", default="lcm-logplayer")
    ap.add_argument("--inside", action="store_true", help=argparse.SUPPRESS)
    argv = [a for a in sys.argv[1:] if a != "--inside"]
    args = ap.parse_args()
    if args.inside:
        return inside(args)
    return outside(args, argv)


if __name__ == "__main__":
    sys.exit(main())
