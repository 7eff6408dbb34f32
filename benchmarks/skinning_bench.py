"""Skinning benchmark: LBS at 1M vertices, 4 influences, 64 bones, AnimKit's vtkLinearBlendSkinning
(LBS and DQS, float32 and float64 points, 1 and 2 OpenMP threads) against numpy and, when
installed, NVIDIA Warp's CPU backend; and blendshapes-then-LBS on a 100k-vertex mesh in the VTK
pipeline against the core alone (the Google Benchmark kernels BM_BlendThenLbs100k and
BM_KeyedBlendThenLbs100k of benchmarks/skinning_bench.cpp). Medians of repeats.

Usage (from a build tree; the interpreter may be a virtual environment made with
--system-site-packages that adds warp-lang, else Warp is skipped):
    PYTHONPATH=BUILD/lib/python3/dist-packages /usr/bin/python3 benchmarks/skinning_bench.py \
        [--repeats 15] [--core-bench BUILD/bin/skinning_bench] [--pipeline-only] \
        [--write-results benchmarks/RESULTS_skinning.md]
--write-results replaces the figures section of that file (between its "figures:begin" and
"figures:end" markers) with this run's tables; --out appends them instead.
    ... skinning_bench.py --profile CASE --frames N [--vertices V]
runs N frames of one pipeline case (see PIPELINE_CASES) and nothing else, for
`valgrind --tool=callgrind` (instructions per frame = difference of two runs / difference of N).

Each thread count runs in its own child process with OMP_NUM_THREADS set. Within a child the
implementations run round-robin (one evaluation of each per round), so that on a shared machine
they see the same load; the wall time and the process CPU time (all threads) are both recorded.

What is timed (per evaluation, then divided by the vertex count):
  - numpy f64: for each of the 4 slots, gather M[idx[:, s]] (V x 3 x 4) and accumulate
    w_s (R p + t); the formula q_i = sum_j w_ij M_j p_i vectorized over vertices;
  - Warp f32: a Warp kernel doing the same per vertex (wp.transform_point of a mat44), CPU device;
  - AnimKit: vtkLinearBlendSkinning.Update() after the skeleton changed (a 64-bone vtkSkeletonSource
    whose bend alternates): the bone matrices and one skinning pass over cached weights, plus the
    output arrays (float32 points: the packed weights, uint16 indices and float weights). Each
    result is checked against numpy.
  - Blendshapes then LBS, 100k float vertices, 2 targets, static pose (the same work on both
    sides: blend with new weights, LBS with unchanged bone matrices). Per round: the core once
    (a child process running BM_BlendThenLbs100k, then BM_KeyedBlendThenLbs100k, 0.2 s of
    iterations each: their mean per iteration), then a block of PIPELINE_FRAMES consecutive frames
    of each pipeline case (block time / frames). Medians over rounds. Cases:
      pipeline_set:   vtkBlendShapeFilter -> vtkLinearBlendSkinning, weights set with SetWeight
                      (0.5 + 0.5 sin(phase), 0.3) and skin.Update() (vs BM_BlendThenLbs100k);
      pipeline_keyed: the same filters, weights keyed (AddWeightKey, the keys of
                      BM_KeyedBlendThenLbs100k), skin.UpdateTimeStep(t), t += 0.01 mod 1 (ParaView's
                      animation case; vs BM_KeyedBlendThenLbs100k);
      rig_keyed:      vtkRigAnimation (ComputeNormals off) on a rig multiblock with the same mesh,
                      targets and weight keys and no joint keys, UpdateTimeStep(t) (vs the keyed core);
      floor:          the same base mesh through vtkTrivialProducer -> vtkPassThrough ->
                      vtkPassThrough, the first one Modified() each frame: VTK's executive and
                      shallow copies alone, no AnimKit code;
      floor1:         the same with one vtkPassThrough (the floor of a single filter);
      floor1_cold:    floor1's Update() alone (timed by itself) after 10 MB have been streamed through
                      the caches before each frame, as the blend and skinning kernels do at 100k
                      vertices: the floor of a single filter in the state a real frame leaves the
                      caches in.
    Each case's output is checked against numpy (blend then LBS) before timing.
"""

import argparse
import datetime
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time

N = 1_000_000
K = 4
BONES = 64
N_PIPELINE = 100_000
PIPELINE_FRAMES = 40

try:
    import warp as wp

    wp.config.quiet = True

    @wp.kernel
    def warp_lbs(p: wp.array(dtype=wp.vec3), idx: wp.array2d(dtype=wp.int32), w: wp.array2d(dtype=wp.float32),
                 m: wp.array(dtype=wp.mat44), q: wp.array(dtype=wp.vec3)):
        i = wp.tid()
        acc = wp.vec3(0.0, 0.0, 0.0)
        for s in range(4):
            acc = acc + w[i, s] * wp.transform_point(m[idx[i, s]], p[i])
        q[i] = acc

except ImportError:
    wp = None


def make_inputs(n, seed=1):
    import numpy as np

    rng = np.random.default_rng(seed)
    p = rng.uniform(0.0, 1.0, size=(n, 3))
    idx = np.stack([rng.integers(0, BONES + 1, size=n) for _ in range(K)], axis=1).astype(np.int32)
    w = rng.uniform(0.05, 1.05, size=(n, K))
    w /= w.sum(axis=1, keepdims=True)
    return p, idx, w


def numpy_lbs(p, idx, w, m):
    """q = sum_s w_s (R_{idx_s} p + t_{idx_s}) with m (#J x 3 x 4)."""
    import numpy as np

    q = np.zeros_like(p)
    for s in range(idx.shape[1]):
        ms = m[idx[:, s]]
        q += w[:, s : s + 1] * (np.einsum("vij,vj->vi", ms[:, :, :3], p) + ms[:, :, 3])
    return q


def skinning_matrices(skeleton_pd):
    """M_j = World_j(pose) World_j(bind)^-1 of a vtkSkeletonSource chain (bind: straight along x)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy

    world = vtk_to_numpy(skeleton_pd.GetPointData().GetArray("WorldTransform")).reshape(-1, 4, 4)
    bind_t = vtk_to_numpy(skeleton_pd.GetPointData().GetArray("BindLocalTranslation"))
    bind = np.tile(np.eye(4), (len(world), 1, 1))
    bind[:, :3, 3] = np.cumsum(bind_t, axis=0)
    return (world @ np.linalg.inv(bind))[:, :3, :]


CORE_CASES = {"core_set": "BM_BlendThenLbs100k", "core_keyed": "BM_KeyedBlendThenLbs100k"}
# Per block of rig_keyed frames: [blend, skinning, RequestData] ms per frame (vtkRigAnimation's
# GetLastRequestTimes).
RIG_SPLIT = []
PIPELINE_CASES = ("pipeline_set", "pipeline_keyed", "rig_keyed", "floor", "floor1", "floor1_cold")


def core_once(core_bench):
    """One run of each core kernel of CORE_CASES at this process's OMP_NUM_THREADS:
    {case: (wall, CPU)} in ms per iteration (the mean over 0.2 s of iterations)."""
    threads = os.environ.get("OMP_NUM_THREADS", "1")
    got = {}
    for key, name in CORE_CASES.items():
        res = subprocess.run(
            [core_bench, "--benchmark_filter=%s/%s/" % (name, threads), "--benchmark_min_time=0.2",
             "--benchmark_format=json"], capture_output=True, text=True, check=True)
        runs = [b for b in json.loads(res.stdout or '{"benchmarks": []}')["benchmarks"]
                if b.get("run_type") == "iteration"]
        if not runs:
            raise SystemExit("%s has no %s/%s: rebuild it from benchmarks/skinning_bench.cpp" % (core_bench, name, threads))
        got[key] = (runs[0]["real_time"], runs[0]["cpu_time"])
    return got


def skeleton_source():
    """The benchmark's 64-bone chain (vtkSkeletonSource, bent and twisted), updated."""
    import animkit

    src = animkit.vtkSkeletonSource()
    src.SetNumberOfBones(BONES)
    src.SetBoneLength(1.0 / BONES)
    src.SetTwistAngle(90.0)
    src.SetBendAngle(120.0)
    src.Update()
    return src


# Keys of the keyed cases (the same as BM_KeyedBlendThenLbs100k's): target 0 follows
# 0.5 + 0.5 sin(t) at t = 0, 0.1, ..., 1 (linear in between), target 1 stays at 0.3.
WEIGHT_KEYS = [(0, 0.1 * k, 0.5 + 0.5 * math.sin(0.1 * k)) for k in range(11)] + [(1, 0.0, 0.3), (1, 1.0, 0.3)]


def keyed_weights(t):
    """The weights the keys of WEIGHT_KEYS give at time t in [0, 1]."""
    k = min(int(t / 0.1), 9)
    u = (t - 0.1 * k) / 0.1
    w0 = (1 - u) * (0.5 + 0.5 * math.sin(0.1 * k)) + u * (0.5 + 0.5 * math.sin(0.1 * (k + 1)))
    return [w0, 0.3]


def pipeline_cases(n, seed=2):
    """The blendshapes-then-LBS cases of PIPELINE_CASES on n float vertices: {case: block}, where
    block(frames) runs that many consecutive frames and returns (wall, CPU) ms per frame. Each case
    is checked against numpy once before (the frame's blend then LBS)."""
    import numpy as np

    import animkit
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkPassThrough

    src = skeleton_source()  # its own source: the 1M-vertex cases change theirs every round
    m = skinning_matrices(src.GetOutput())
    p, idx, w = make_inputs(n, seed=seed)
    rng = np.random.default_rng(3)
    p32 = p.astype(np.float32)
    base = vtkPolyData()
    bp = vtkPoints()
    bp.SetData(numpy_to_vtk(p32, deep=1))
    base.SetPoints(bp)
    for name, values in (("SkinJointIndices", idx), ("SkinWeights", w)):
        a = numpy_to_vtk(values, deep=1)
        a.SetName(name)
        base.GetPointData().AddArray(a)
    targets, target_points = [], []
    for i in range(2):
        q = (p + rng.normal(scale=0.01, size=p.shape)).astype(np.float32)
        t = vtkPolyData()
        tp = vtkPoints()
        tp.SetData(numpy_to_vtk(q, deep=1))
        t.SetPoints(tp)
        label = vtkStringArray()
        label.SetName("Name")
        label.InsertNextValue("T%d" % i)
        t.GetFieldData().AddArray(label)
        targets.append(t)
        target_points.append(q.astype(np.float64))

    def check(name, output, weights, bones=m):
        f = p32.astype(np.float64) + sum(wi * (q - p32) for wi, q in zip(weights, target_points))
        got = vtk_to_numpy(output.GetPoints().GetData()).astype(np.float64)
        err = float(np.abs(got - numpy_lbs(f, idx, w, bones)).max())
        if err > 2e-6:
            raise SystemExit("%s differs from numpy by %g" % (name, err))

    def timed(step):
        def block(frames):
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(frames):
                step()
            return 1e3 * (time.perf_counter() - t0) / frames, 1e3 * (time.process_time() - c0) / frames
        return block

    def blend_skin():
        blend = animkit.vtkBlendShapeFilter()
        blend.SetBaseData(base)
        for t in targets:
            blend.AddTargetData(t)
        skin = animkit.vtkLinearBlendSkinning()
        skin.SetMeshConnection(blend.GetOutputPort())
        skin.SetSkeletonConnection(src.GetOutputPort())
        return blend, skin

    cases = {}
    # pipeline_set: static weights changed with SetWeight (a Modified() per frame).
    blend_s, skin_s = blend_skin()
    phase = {"x": 0.0}

    def set_frame():
        phase["x"] += 0.01
        blend_s.SetWeight(0, 0.5 + 0.5 * math.sin(phase["x"]))
        blend_s.SetWeight(1, 0.3)
        skin_s.Update()

    set_frame()
    check("pipeline_set", skin_s.GetOutput(), [0.5 + 0.5 * math.sin(phase["x"]), 0.3])
    cases["pipeline_set"] = timed(set_frame)

    # pipeline_keyed: weight tracks, frames requested by time.
    blend_k, skin_k = blend_skin()
    for target, t, value in WEIGHT_KEYS:
        blend_k.AddWeightKey(target, t, value)
    clock = {"frame": 0}

    def keyed_step(alg):
        def step():
            clock["frame"] += 1
            alg.UpdateTimeStep(0.01 * (clock["frame"] % 100))
        return step

    skin_k.UpdateTimeStep(0.37)
    check("pipeline_keyed", skin_k.GetOutput(), keyed_weights(0.37))
    cases["pipeline_keyed"] = timed(keyed_step(skin_k))

    # rig_keyed: one vtkRigAnimation on the rig multiblock (Mesh, Skeleton with the weight keys and
    # no joint keys, BlendShapes), normals off (the core computes none).
    skeleton = vtkPolyData()
    skeleton.DeepCopy(src.GetOutput())
    keys = numpy_to_vtk(np.array(WEIGHT_KEYS, dtype=np.float64), deep=1)
    keys.SetName("BlendShapeWeightKeys")
    skeleton.GetFieldData().AddArray(keys)
    for name, value in (("ValueInterpolation", 1), ("RotationInterpolation", 1), ("Cycle", 0)):
        a = numpy_to_vtk(np.array([value], dtype=np.int32), deep=1)
        a.SetName(name)
        skeleton.GetFieldData().AddArray(a)
    shapes = vtkMultiBlockDataSet()
    for i, t in enumerate(targets):
        shapes.SetBlock(i, t)
    rig_data = vtkMultiBlockDataSet()
    for i, (name, block) in enumerate((("Mesh", base), ("Skeleton", skeleton), ("BlendShapes", shapes))):
        rig_data.SetBlock(i, block)
        rig_data.GetMetaData(i).Set(vtkMultiBlockDataSet.NAME(), name)
    rig = animkit.vtkRigAnimation()
    rig.SetInputData(rig_data)
    rig.SetComputeNormals(False)
    rig.UpdateTimeStep(0.37)
    # Joints without keys keep their bind transforms, so the rig's bone matrices are identities
    # (the LBS kernel's arithmetic does not depend on the values).
    check("rig_keyed", rig.GetOutput(), keyed_weights(0.37), skinning_matrices(rig.GetOutput(1)))
    rig_step = keyed_step(rig)

    def rig_block(frames):
        # The wall and CPU time of the block, and the rig's own split of its frames
        # (GetLastRequestTimes: blend step, skinning step, whole RequestData; ms per frame).
        split = [0.0, 0.0, 0.0]
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(frames):
            rig_step()
            times = rig.GetLastRequestTimes()
            for i in range(3):
                split[i] += times[i]
        wall_ms, cpu_ms = 1e3 * (time.perf_counter() - t0) / frames, 1e3 * (time.process_time() - c0) / frames
        RIG_SPLIT.append([1e3 * x / frames for x in split])
        return wall_ms, cpu_ms

    cases["rig_keyed"] = rig_block

    # floor: two pass-through filters on the base mesh, the first modified every frame.
    first, second = vtkPassThrough(), vtkPassThrough()
    first.SetInputData(base)
    second.SetInputConnection(first.GetOutputPort())

    def floor_frame():
        first.Modified()
        second.Update()

    floor_frame()
    cases["floor"] = timed(floor_frame)

    # floor1: one pass-through filter, modified every frame (a pipeline of one algorithm after the
    # producer, as a single filter doing blendshapes then skinning would be).
    only = vtkPassThrough()
    only.SetInputData(base)

    def floor1_frame():
        only.Modified()
        only.Update()

    floor1_frame()
    cases["floor1"] = timed(floor1_frame)

    # floor1_cold: the same filter's Update alone, each after 10 MB streamed through the caches.
    stream = np.ones(10_000_000 // 8)

    def floor1_cold_block(frames):
        wall = cpu = 0.0
        for _ in range(frames):
            stream[:] += 1.0
            t0, c0 = time.perf_counter(), time.process_time()
            floor1_frame()
            wall += time.perf_counter() - t0
            cpu += time.process_time() - c0
        return 1e3 * wall / frames, 1e3 * cpu / frames

    cases["floor1_cold"] = floor1_cold_block
    return cases


def child_animkit(repeats, core_bench=None, pipeline_only=False):
    """Times numpy, Warp, AnimKit and the pipeline cases round-robin (and, with `core_bench`, the
    core's blendshapes-then-LBS once per round, so that pipeline and core see the same load);
    prints a JSON dict of medians (ms)."""
    import numpy as np

    import animkit
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    out = {}
    cases = {}
    src = skeleton_source()
    if pipeline_only:
        return time_cases(out, cases, src, repeats, core_bench)
    p, idx, w = make_inputs(N)
    m = skinning_matrices(src.GetOutput())
    reference = numpy_lbs(p, idx, w, m)
    single = os.environ.get("OMP_NUM_THREADS") == "1"
    if single:
        cases["numpy_f64"] = lambda: numpy_lbs(p, idx, w, m)
    if single and wp is not None:
        wp.init()
        m44 = np.tile(np.eye(4), (len(m), 1, 1))
        m44[:, :3, :] = m
        pa = wp.array(p.astype(np.float32), dtype=wp.vec3, device="cpu")
        ia = wp.array(idx, dtype=wp.int32, device="cpu")
        wa = wp.array(w.astype(np.float32), dtype=wp.float32, device="cpu")
        ma = wp.array(m44.astype(np.float32), dtype=wp.mat44, device="cpu")
        qa = wp.zeros(N, dtype=wp.vec3, device="cpu")

        def run_warp():
            wp.launch(warp_lbs, dim=N, inputs=[pa, ia, wa, ma, qa], device="cpu")
            wp.synchronize()

        run_warp()
        out["warp_max_error"] = float(np.abs(qa.numpy() - reference).max())
        out["warp_version"] = wp.__version__
        cases["warp_f32"] = run_warp

    for dtype in ("float32", "float64"):
        mesh = vtkPolyData()
        pts = vtkPoints()
        pts.SetData(numpy_to_vtk(p.astype(dtype), deep=1))
        mesh.SetPoints(pts)
        for name, values in (("SkinJointIndices", idx), ("SkinWeights", w)):
            a = numpy_to_vtk(values, deep=1)
            a.SetName(name)
            mesh.GetPointData().AddArray(a)
        for method in ("lbs", "dqs"):
            f = animkit.vtkLinearBlendSkinning()
            f.SetMeshData(mesh)
            f.SetSkeletonConnection(src.GetOutputPort())
            if method == "dqs":
                f.SetMethodToDualQuaternion()
            f.Update()
            if method == "lbs":
                got = vtk_to_numpy(f.GetOutput().GetPoints().GetData()).astype(np.float64)
                err = float(np.abs(got - reference).max())
                out["max_error_%s" % dtype] = err
                if err > (2e-6 if dtype == "float32" else 1e-12):
                    raise SystemExit("AnimKit LBS (%s) differs from numpy by %g" % (dtype, err))
            cases["animkit_%s_%s" % (method, dtype)] = f.Update

    return time_cases(out, cases, src, repeats, core_bench)


def time_cases(out, cases, src, repeats, core_bench):
    """The round-robin of `cases` (1M-vertex LBS/DQS; src's bend alternates before each AnimKit
    evaluation), the pipeline cases and the core; adds medians (ms) to `out` and prints it."""
    pipeline = pipeline_cases(N_PIPELINE)
    keys = list(cases) + list(pipeline) + (list(CORE_CASES) if core_bench else [])
    wall = {k: [] for k in keys}
    cpu = {k: [] for k in keys}
    out["load_average_start"] = os.getloadavg()
    for r in range(repeats):
        if core_bench:
            for key, (cw, cc) in core_once(core_bench).items():
                wall[key].append(cw)
                cpu[key].append(cc)
        for key, block in pipeline.items():
            w_ms, c_ms = block(PIPELINE_FRAMES)
            wall[key].append(w_ms)
            cpu[key].append(c_ms)
        for key, fn in cases.items():
            if key.startswith("animkit"):
                src.SetBendAngle(120.0 if len(wall[key]) % 2 else 119.0)
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall[key].append(1e3 * (time.perf_counter() - t0))
            cpu[key].append(1e3 * (time.process_time() - c0))
    for key in keys:
        out[key] = statistics.median(wall[key])
        out[key + "_cpu"] = statistics.median(cpu[key])
    if RIG_SPLIT:
        for i, name in enumerate(("rig_split_blend", "rig_split_skin", "rig_split_request")):
            out[name] = statistics.median(b[i] for b in RIG_SPLIT)
    out["load_average_end"] = os.getloadavg()
    print(json.dumps(out))


def profile(case, frames, n):
    """Runs `frames` frames of one pipeline case on n vertices (for callgrind; nothing is timed)."""
    pipeline_cases(n)[case](frames)


def run_child(args, threads):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [sys.executable, __file__, "--child", "--repeats", str(args.repeats)]
    if args.core_bench:
        cmd += ["--core-bench", args.core_bench]
    if args.pipeline_only:
        cmd += ["--pipeline-only"]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def machine():
    info = {"python": platform.python_version(), "platform": platform.platform()}
    try:
        with open("/proc/cpuinfo") as f:
            info["cpu"] = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    info["cores"] = os.cpu_count()
    info["load_average"] = os.getloadavg()
    return info


def loads(*triples):
    return ", ".join(" ".join("%.1f" % x for x in t) for t in triples)


def report(results, info, load_before, args):
    """The figures section (Markdown) of one run."""
    r1, r2 = results[1], results[2]

    def ns(ms, n=N):
        return 1e6 * ms / n

    def cell(r, key, n=N):
        return "%.1f / %.1f (%.1f / %.1f)" % (r[key], r[key + "_cpu"], ns(r[key], n), ns(r[key + "_cpu"], n))

    command = "PYTHONPATH=%s %s benchmarks/skinning_bench.py --repeats %d" % (
        os.environ.get("PYTHONPATH", ""), sys.executable, args.repeats)
    if args.core_bench:
        command += " --core-bench " + args.core_bench
    if args.pipeline_only:
        command += " --pipeline-only"
    lines = ["## Figures: run of %s" % datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), ""]
    if args.write_results:
        command += " --write-results " + args.write_results
    lines.append("Command: `%s`." % command)
    lines.append("")
    lines.append("Machine: %s, %s cores, %s, Python %s; load average (1, 5, 15 min) before the run %s, after %s; "
                 "in the one-thread child at its start and end %s, in the two-thread child %s." % (
                     info.get("cpu"), info["cores"], info["platform"], info["python"], loads(load_before),
                     loads(info["load_average"]), loads(r1["load_average_start"], r1["load_average_end"]),
                     loads(r2["load_average_start"], r2["load_average_end"])))
    lines.append("")
    if "numpy_f64" in r1:
        lines.append("LBS, %d vertices, %d influences, %d bones (%d joints); median ms per evaluation, wall / "
                     "process CPU (ns per vertex, wall / CPU), %d rounds:" % (N, K, BONES, BONES + 1, args.repeats))
        lines.append("")
        lines.append("| implementation | 1 thread | 2 threads |")
        lines.append("| --- | --- | --- |")
        lines.append("| numpy float64 | %s | - |" % cell(r1, "numpy_f64"))
        if "warp_f32" in r1:
            lines.append("| Warp %s CPU float32 | %s | - |" % (r1["warp_version"], cell(r1, "warp_f32")))
        for key, label in [("animkit_lbs_float32", "AnimKit LBS float32 points"),
                           ("animkit_lbs_float64", "AnimKit LBS float64 points"),
                           ("animkit_dqs_float32", "AnimKit DQS float32 points"),
                           ("animkit_dqs_float64", "AnimKit DQS float64 points")]:
            lines.append("| %s | %s | %s |" % (label, cell(r1, key), cell(r2, key)))
        lines.append("")
        lines.append("Max |AnimKit - numpy|: %.1e (float32 points), %.1e (float64)." % (
            r1["max_error_float32"], r1["max_error_float64"]))
        if "warp_max_error" in r1:
            lines.append("Max |Warp - numpy|: %.1e." % r1["warp_max_error"])
        lines.append("")
    lines.append("Blendshapes (2 targets) then LBS, %d vertices, float32 points, static pose; ms per frame "
                 "(mean of a block of %d frames, median over %d rounds), wall / process CPU; ratio: over the "
                 "core's time with the same weight source, wall / CPU (on a loaded machine only the CPU "
                 "ratio means anything):" % (N_PIPELINE, PIPELINE_FRAMES, args.repeats))
    lines.append("")
    lines.append("| | 1 thread | ratio | 2 threads | ratio |")
    lines.append("| --- | --- | --- | --- | --- |")
    rows = [("core_set", None, "core alone, weights set each frame (BM_BlendThenLbs100k)"),
            ("core_keyed", None, "core alone, keyed weights (BM_KeyedBlendThenLbs100k)"),
            ("pipeline_set", "core_set", "vtkBlendShapeFilter -> vtkLinearBlendSkinning, SetWeight + Update"),
            ("pipeline_keyed", "core_keyed", "vtkBlendShapeFilter -> vtkLinearBlendSkinning, keyed, UpdateTimeStep"),
            ("rig_keyed", "core_keyed", "vtkRigAnimation (normals off), keyed, UpdateTimeStep"),
            ("floor", None, "floor: producer -> vtkPassThrough -> vtkPassThrough (no AnimKit code)"),
            ("floor1", None, "floor of one filter: producer -> vtkPassThrough"),
            ("floor1_cold", None, "the same, its Update alone after 10 MB streamed through the caches")]
    for key, ref, label in rows:
        if key not in r1:
            continue
        cells = []
        for r in (r1, r2):
            cells.append("%.3f / %.3f" % (r[key], r[key + "_cpu"]))
            cells.append("%.2f / %.2f" % (r[key] / r[ref], r[key + "_cpu"] / r[ref + "_cpu"])
                         if ref and ref in r else "-")
        lines.append("| %s | %s |" % (label, " | ".join(cells)))
    lines.append("")
    if "core_set" in r1:
        for t, r in ((1, r1), (2, r2)):
            lines.append("%d thread%s, wall: pipeline - core = %.3f ms (SetWeight), %.3f ms (keyed), rig - core = "
                         "%.3f ms; floor %.3f ms (one filter: %.3f ms, %.3f ms with cold caches); 10 %% of the core "
                         "is %.3f ms." % (
                             t, "s" if t > 1 else "", r["pipeline_set"] - r["core_set"],
                             r["pipeline_keyed"] - r["core_keyed"], r["rig_keyed"] - r["core_keyed"], r["floor"],
                             r["floor1"], r["floor1_cold"], 0.1 * r["core_set"]))
        lines.append("")
    if "rig_split_request" in r1:
        lines.append("vtkRigAnimation's own split of its frame (GetLastRequestTimes, median of the blocks' means, "
                     "ms): blend step / skinning step / rest of RequestData (track evaluation, assembling the "
                     "outputs) / outside RequestData (the executive's pass and the Python call):")
        lines.append("")
        lines.append("| | blend | skinning | rest of RequestData | outside RequestData | core alone (keyed) |")
        lines.append("| --- | --- | --- | --- | --- | --- |")
        for t, r in ((1, r1), (2, r2)):
            lines.append("| %d thread%s | %.3f | %.3f | %.3f | %.3f | %.3f |" % (
                t, "s" if t > 1 else "", r["rig_split_blend"], r["rig_split_skin"],
                r["rig_split_request"] - r["rig_split_blend"] - r["rig_split_skin"],
                r["rig_keyed"] - r["rig_split_request"], r["core_keyed"]))
        lines.append("")
    return "\n".join(lines)


BEGIN, END = "<!-- figures:begin -->", "<!-- figures:end -->"


def write_results(path, text):
    """Replaces the text between the BEGIN and END markers of `path` with `text`."""
    with open(path) as f:
        old = f.read()
    if BEGIN not in old or END not in old:
        raise SystemExit("%s has no %s ... %s section to replace" % (path, BEGIN, END))
    head, rest = old.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    with open(path, "w") as f:
        f.write(head + BEGIN + "\n" + text + "\n" + END + tail)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--core-bench")
    ap.add_argument("--out", help="append the figures to this file")
    ap.add_argument("--write-results", help="replace the figures section of this file (RESULTS_skinning.md)")
    ap.add_argument("--pipeline-only", action="store_true", help="only the 100k blendshapes-then-LBS cases")
    ap.add_argument("--profile", choices=PIPELINE_CASES, help="run FRAMES frames of one case, time nothing")
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--vertices", type=int, default=N_PIPELINE)
    ap.add_argument("--child", action="store_true")
    args = ap.parse_args()
    if args.profile:
        profile(args.profile, args.frames, args.vertices)
        return
    if args.child:
        child_animkit(args.repeats, args.core_bench, args.pipeline_only)
        return
    load_before = os.getloadavg()
    results = {t: run_child(args, t) for t in (1, 2)}
    info = machine()
    text = report(results, info, load_before, args)
    print(text)
    print(json.dumps({"results": results, "machine": info}, indent=1), file=sys.stderr)
    if args.out:
        with open(args.out, "a") as f:
            f.write("\n" + text)
    if args.write_results:
        write_results(args.write_results, text)


if __name__ == "__main__":
    main()
