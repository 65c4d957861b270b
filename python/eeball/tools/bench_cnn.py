#!/usr/bin/env python3
"""Speed of the ball CNN: this engine (every SIMD level the machine has) against LiteRT
(XNNPACK), ONNX Runtime and OpenCV DNN - one process run, the same exported model, one thread,
one patch per call (as on the robot).

    eeball-bench-cnn [--json] [--model config/models] [--measurements 3600] [--bench-exe PATH]

Our engine is timed in C++ (build/bin/cnn_bench, steady clock per call); the peers are timed
in Python around the runtime call only (inputs set outside the timed region); the per-call
Python timing overhead is measured and reported separately (python_overhead_us) and
subtracted for the speed-up figures (speedup_* use the peer's median minus that overhead).
Shared machines are noisy, so everything is measured in --rounds interleaved rounds (ours, then
each peer, per round); every runtime, ours included, is reported from its median round (the round
whose full-pass median is the median of the rounds' - the lower middle one for an even count; all
the same rule, never the fastest), and the per-round medians are listed (*_per_round).

Early-exit mean (ee_mean_us): ours is the measured mean per patch of the full pipeline
(stage 1, stage 2 only when the exit does not reject) over the test-vector patches (each patch
timed in 7 rounds, its median taken, then the mean over patches; full_pass_mean_us is the same
for the full CNN);
for the peers it is stage1 + (1 - exit_rate) * stage2 with the same exit rate. With --eval
(default: MODEL/evaluation.json, the eeball-evaluate --json output shipped with the model)
exit_rate is the early-exit share of the validation split and every ee_mean_us, ours included,
is stage1 + (1 - exit_rate) * stage2 from the medians (a patch's cost does not depend on its
content, only on whether it exits); ours' pass over the test vectors is then listed as
ee_mean_testvectors_us. Without that file the test-vector exit rate is used (see
"exit_rate_source"). ours.<level>.ee_measured_us_mean is that measured pass (the test vectors'
patches with their real exit decisions) unless simulator candidates are available: with
with eeball.native built (same build folder), --cand-frames simulator frames (seed --cand-seed, both
cameras) are rendered into a temporary folder, the robot's candidate modules cut their patches, and
cnn_bench times the early-exit pipeline over those real candidates with their real exit decisions
(every candidate timed in 7 rounds, median per candidate, mean over candidates; its full pass the same
way, for the ratio); ee_measured_source says which it is.

LiteRT through its native C API (litert_c): the C++ tool litert_bench (built where the
ai-edge-litert wheel's libLiteRt.so is found) runs the CompiledModel API on the CPU (XNNPACK), one
thread, steady clock per call, on the same test-vector patches: litert_c.full_us_median (batch 1),
litert_c.batch30_us_per_patch_median (a batch-30 .tflite exported here from the Keras network into a
temporary folder, per-call time / 30) and litert_c.overhead_us_median (a 1-element x + 1 .tflite
through the same path). Input preparation: our engine takes the uint8 patch and converts inside
its call; litert_c's main figures include the same uint8 -> float conversion (into LiteRT's input
buffer) inside the timed call, *_run_only convert outside and time the run alone; the Python peers
(litert, onnxruntime, opencv) get a ready float tensor set outside the timed call, as before. The
same litert_bench process times our engine at batch 30 through its batch call (stage1Batch of the
30 patches, then stage2 of each: the full CNN of 30 patches; ours.<level>.batch30_us_per_patch_median
= that / 30) and, for comparison, as 30 consecutive full passes
(ours.<level>.batch30_consecutive_us_per_patch_median).
"""
import argparse
import json
import os
import shutil
import statistics
import struct
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("TF_CPP_MIN_LOG_LEVEL", "3")

import numpy as np  # noqa: E402

from eeball import paths  # noqa: E402
from eeball.bus.procstat import cpu_model  # noqa: E402


def read_test_vectors(path: Path):
    b = path.read_bytes()
    assert b[:4] == b"EETV", f"{path}: not a test vector file"
    _, n, nfull, ns = struct.unpack_from("<IIII", b, 4)
    et, at = struct.unpack_from("<ff", b, 20)
    off = 28 + 4 * ns
    patches = np.frombuffer(b, np.uint8, n * 3072, off).reshape(n, 32, 32, 3); off += n * 3072
    exit_conf = np.frombuffer(b, "<f4", n, off); off += 4 * n
    s2 = np.frombuffer(b, "<f4", 3 * n, off).reshape(n, 3); off += 12 * n
    full = np.frombuffer(b, "<f4", 3 * n, off).reshape(n, 3)
    return {"patches": patches, "exit_conf": exit_conf, "stage2": s2, "full": full,
            "exit_threshold": et, "accept_threshold": at}


def stats(us):
    a = np.asarray(us)
    return {"median": float(np.median(a)), "mean": float(a.mean()), "std": float(a.std()),
            "min": float(a.min()), "max": float(a.max())}


def time_calls(fn, inputs, n, warmup=500):
    for i in range(warmup):
        fn(inputs[i % len(inputs)])
    out = np.empty(n)
    pc = time.perf_counter_ns
    for i in range(n):
        x = inputs[i % len(inputs)]
        t0 = pc()
        fn(x)
        out[i] = pc() - t0
    return stats(out / 1000.0)


def python_overhead(n):
    def nop(_):
        return None
    return time_calls(nop, [None], n)["median"]


# ------------------------------------------------------------------------------ peers
def litert_runner(path: Path):
    from ai_edge_litert.interpreter import Interpreter
    it = Interpreter(model_path=str(path), num_threads=1)
    it.allocate_tensors()
    inp = it.get_input_details()[0]["index"]
    outs = [d["index"] for d in it.get_output_details()]

    def prepare(x):
        it.set_tensor(inp, x)

    def run(_):
        it.invoke()

    def result():
        return [it.get_tensor(o) for o in outs]
    return prepare, run, result


def onnx_runner(path: Path):
    import onnxruntime as ort
    so = ort.SessionOptions()
    so.intra_op_num_threads = 1
    so.inter_op_num_threads = 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    sess = ort.InferenceSession(str(path), so, providers=["CPUExecutionProvider"])
    name = sess.get_inputs()[0].name
    state = {}

    def prepare(x):
        state["feed"] = {name: x}

    def run(_):
        state["out"] = sess.run(None, state["feed"])

    def result():
        return state["out"]
    return prepare, run, result


def opencv_runner(path: Path):
    import cv2
    cv2.setNumThreads(1)
    net = cv2.dnn.readNetFromONNX(str(path))
    names = net.getUnconnectedOutLayersNames()
    state = {}

    def prepare(x):
        net.setInput(x)

    def run(_):
        state["out"] = net.forward(names)

    def result():
        return list(state["out"])
    return prepare, run, result


def bench_peer(make, files, tv, n):
    """Times full, stage1, stage2 (inputs prepared outside the timed call)."""
    x = tv["patches"].astype(np.float32)
    res = {}
    feats = None
    for stage in ("full", "stage1", "stage2"):
        prepare, run, result = make(files[stage])
        if stage == "stage2":
            inputs = feats
        else:
            inputs = [x[i:i + 1] for i in range(min(len(x), 256))]
        # correctness against the Keras vectors (first 64 patches)
        diffs = []
        for i in range(min(64, len(inputs))):
            prepare(inputs[i])
            run(None)
            out = result()
            if stage == "full":
                diffs.append(np.abs(out[0].reshape(-1) - tv["full"][i]).max())
            elif stage == "stage1":
                conf = [o for o in out if o.size == 1][0].reshape(-1)[0]
                diffs.append(abs(conf - tv["exit_conf"][i]))
            else:
                diffs.append(np.abs(out[0].reshape(-1) - tv["stage2"][i]).max())
        if stage == "stage1":
            prepare(inputs[0])
            run(None)
            feats = []
            for i in range(len(inputs)):
                prepare(inputs[i])
                run(None)
                feats.append(np.ascontiguousarray([o for o in result() if o.size == 2048][0].reshape(1, 16, 16, 8),
                                                  np.float32))
        # timing: prepare outside, run timed; cycle inputs
        t = np.empty(n)
        pc = time.perf_counter_ns
        for i in range(300):
            prepare(inputs[i % len(inputs)])
            run(None)
        for i in range(n):
            prepare(inputs[i % len(inputs)])
            t0 = pc()
            run(None)
            t[i] = pc() - t0
        res[stage] = stats(t / 1000.0)
        res[stage]["max_abs_diff_vs_keras"] = float(max(diffs))
    return res


# ------------------------------------------------------------------------------ main
def find_bench(explicit):
    if explicit:
        return Path(explicit)
    try:
        return paths.binary("cnn_bench")
    except paths.NotBuilt as e:
        sys.exit(f"{e}; or pass --bench-exe")


def find_litert_bench():
    """litert_bench, built only where the LiteRT C API was found (None otherwise)."""
    try:
        return paths.binary("litert_bench")
    except paths.NotBuilt:
        return None


def export_litert_models(model_dir: Path, out_dir: Path) -> None:
    """ball_full_b30.tflite (the Keras full network at a fixed batch of 30) and trivial.tflite
    (y = x + 1 on one float) into out_dir; run in a child process (keeps TensorFlow out of the
    process that times the Python peers)."""
    os.environ.setdefault("CUDA_VISIBLE_DEVICES", "")
    import keras
    import tensorflow as tf
    from tensorflow.python.framework.convert_to_constants import convert_variables_to_constants_v2
    from eeball.nn import model as M  # noqa: F401 - registers BallHead
    ee = keras.models.load_model(model_dir / "ball_ee_cnn.keras", compile=False)
    full = keras.Model(ee.input, ee.outputs[1], name="ball_full")

    def convert(fn):
        frozen = convert_variables_to_constants_v2(fn.get_concrete_function())
        return tf.lite.TFLiteConverter.from_concrete_functions([frozen]).convert()

    @tf.function(input_signature=[tf.TensorSpec([30, 32, 32, 3], tf.float32, name="input")])
    def batch30(x):
        return {"out0": full(x, training=False)}

    @tf.function(input_signature=[tf.TensorSpec([1, 1], tf.float32, name="input")])
    def trivial(x):
        return {"out0": x + 1.0}
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "ball_full_b30.tflite").write_bytes(convert(batch30))
    (out_dir / "trivial.tflite").write_bytes(convert(trivial))


def write_plain_vectors(path: Path, patches: np.ndarray, like: Path) -> None:
    """A test-vector file (src/eeball/cnn/TestVectors.h) holding only patches (no Keras outputs, which
    cnn_bench's timing does not read), thresholds copied from `like`."""
    import zlib
    b = like.read_bytes()
    version = struct.unpack_from("<I", b, 4)[0]
    et, at = struct.unpack_from("<ff", b, 20)
    n = len(patches)
    out = bytearray(b"EETV" + struct.pack("<IIII", version, n, 0, 0) + struct.pack("<ff", et, at))
    out += np.ascontiguousarray(patches, np.uint8).tobytes()
    out += bytes(4 * n + 12 * n + 12 * n)
    out += struct.pack("<I", zlib.crc32(bytes(out)) & 0xFFFFFFFF)
    path.write_bytes(bytes(out))


def candidate_patches(frames: int, seed: int, folder: Path):
    """Real candidates of simulator frames: render `frames` frames (seed, both cameras), run the robot's
    candidate modules (eeball.native) on them. Returns (patches uint8 [N,32,32,3], info) or raises."""
    from multiprocessing import Pool
    from eeball.training import build_dataset as B
    with Pool(2) as pool:
        B.render_frames(seed, frames, folder, pool, quiet=True)
    _, patches, _ = B.run_candidates(folder)
    return patches, {"frames": frames, "seed": seed, "candidates": int(len(patches)),
                     "candidates_per_frame": float(len(patches) / max(1, frames)),
                     "extractor": "eeball.native.CandidateStage"}


def median_round(rounds: list, key):
    """The round whose key is the median of the rounds' (the lower middle one for an even count): the
    rule every runtime is reported by, so no runtime is shown from its luckiest round."""
    ordered = sorted(rounds, key=key)
    return ordered[(len(ordered) - 1) // 2]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    ap.add_argument("--model", default=str(paths.models_dir()), help="folder with the exported files")
    ap.add_argument("--measurements", type=int, default=3600)
    ap.add_argument("--bench-exe")
    ap.add_argument("--skip-peers", action="store_true")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved measurement rounds (>= 1)")
    ap.add_argument("--eval", help="eeball-evaluate --json output whose validation early-exit share "
                                   "weights the EE means (default: MODEL/evaluation.json if present)")
    ap.add_argument("--skip-litert-c", action="store_true", help="no LiteRT C API run (litert_bench)")
    ap.add_argument("--cand-frames", type=int, default=100,
                    help="simulator frames whose real candidates time the early-exit pipeline (0: test vectors)")
    ap.add_argument("--cand-seed", type=int, default=7)
    ap.add_argument("--export-litert-models", metavar="DIR", help=argparse.SUPPRESS)  # internal
    args = ap.parse_args(argv)
    md = Path(args.model)
    if args.export_litert_models:
        export_litert_models(md, Path(args.export_litert_models))
        return
    tv = read_test_vectors(md / "test_vectors.bin")
    n = args.measurements

    exe = find_bench(args.bench_exe)

    def run_ours():
        return json.loads(subprocess.run(
            [str(exe), "--stage1", str(md / "ball_stage1.eenn"), "--stage2", str(md / "ball_stage2.eenn"),
             "--vectors", str(md / "test_vectors.bin"), "--measurements", str(n)],
            check=True, capture_output=True, text=True).stdout)
    if args.rounds < 1:
        sys.exit("--rounds must be at least 1")
    raw_runs = [run_ours()]
    out = {}
    exit_rate = float(next(iter(raw_runs[0]["levels"].values()))["exit_rate"])
    exit_rate_source = "test-vector patches of the export (no validation evaluation given)"
    from_validation = False
    eval_path = Path(args.eval) if args.eval else md / "evaluation.json"
    if args.eval or eval_path.exists():
        ev = json.loads(eval_path.read_text())
        exit_rate = float(ev["validation"]["early_exit_rate"])
        exit_rate_source = f"validation split, {eval_path}"
        from_validation = True

    def ee_estimate(stage1_us, stage2_us):
        """Mean per patch of the early-exit pipeline at exit_rate."""
        return stage1_us + (1 - exit_rate) * stage2_us

    def summarize(raw):
        res = {}
        for lvl, v in raw["levels"].items():
            res[lvl] = {
                "full_us_median": v["full"]["median"], "stage1_us_median": v["stage1"]["median"],
                "stage2_us_median": v["stage2"]["median"],
                # validation-weighted estimate when an evaluation is given, else the measured pass
                "ee_mean_us": (ee_estimate(v["stage1"]["median"], v["stage2"]["median"])
                               if from_validation else v["ee_pass_mean"]["median"]),
                "ee_mean_testvectors_us": v["ee_pass_mean"]["median"],
                "testvectors_exit_rate": v["exit_rate"],
                "full_pass_mean_us": v["full_pass_mean"]["median"],
                "ee_pipeline_us_mean_per_call": v["ee_pipeline"]["mean"],
                "ee_pipeline_us_median": v["ee_pipeline"]["median"],
                "stage1_plus_stage2_us_median": v["ee_full"]["median"],
                "ee_mean_estimate_us": ee_estimate(v["stage1"]["median"], v["stage2"]["median"]),
                "table": {"full": v["full"], "ee_full": v["ee_full"], "stage1": v["stage1"],
                          "stage2": v["stage2"], "ee_pipeline": v["ee_pipeline"]},
            }
        return res
    raw = raw_runs[0]
    best = raw["best"]
    out.update({"measurements": n, "model": str(md), "bench_exe": str(exe), "best_level": best,
                "exit_rate": exit_rate, "exit_rate_source": exit_rate_source,
                "cpu": cpu_model("?"), "ours_timer_overhead_us": raw["timer_overhead_us_median"]})
    po = python_overhead(n)
    out["python_overhead_us"] = po
    import tempfile
    lt_tmp = tempfile.TemporaryDirectory(prefix="eeball-bench-cnn-")
    lt_exe = None if args.skip_litert_c else find_litert_bench()
    lt_runs, lt_error = [], None
    if args.skip_litert_c:
        lt_error = "skipped (--skip-litert-c)"
    elif lt_exe is None:
        lt_error = ("unavailable: litert_bench not built (libLiteRt.so of the ai-edge-litert wheel not found "
                    "at configure time; configure with -DCMAKE_PREFIX_PATH=<.venv site-packages>)")
    else:
        ex = subprocess.run([sys.executable, "-m", "eeball.tools.bench_cnn", "--model", str(md),
                             "--export-litert-models", lt_tmp.name], capture_output=True, text=True)
        if ex.returncode != 0:
            lt_error = f"batch-30/trivial export failed: {ex.stderr.strip().splitlines()[-1:]}"

    def run_litert_c():
        d = Path(lt_tmp.name)
        r = subprocess.run([str(lt_exe), "--full", str(md / "ball_full.tflite"),
                            "--batch30", str(d / "ball_full_b30.tflite"), "--trivial", str(d / "trivial.tflite"),
                            "--vectors", str(md / "test_vectors.bin"), "--stage1", str(md / "ball_stage1.eenn"),
                            "--stage2", str(md / "ball_stage2.eenn"), "--measurements", str(n), "--threads", "1"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            return {"error": (r.stderr.strip().splitlines() or ["?"])[-1]}
        return json.loads(r.stdout)
    peers = {} if args.skip_peers else {"litert": (litert_runner, "tflite"), "onnxruntime": (onnx_runner, "onnx"),
                                        "opencv": (opencv_runner, "onnx")}
    rounds = {name: [] for name in peers}
    for rnd in range(args.rounds):
        if rnd > 0:
            raw_runs.append(run_ours())
        if lt_error is None:
            lt_runs.append(run_litert_c())
        for name, (make, ext) in peers.items():
            files = {"full": md / f"ball_full.{ext}", "stage1": md / f"ball_stage1.{ext}",
                     "stage2": md / f"ball_stage2.{ext}"}
            try:
                rounds[name].append(bench_peer(make, files, tv, n))
            except Exception as e:  # noqa: BLE001 - report, keep going
                rounds[name].append({"error": f"{type(e).__name__}: {e}"})
    if not args.skip_peers:
        for name, rs in rounds.items():
            ok = [r for r in rs if "error" not in r]
            if not ok:
                out[name] = {"error": rs[0]["error"]}
                continue
            r = median_round(ok, lambda r: r["full"]["median"])
            out[name] = {
                "full_us_median": r["full"]["median"], "stage1_us_median": r["stage1"]["median"],
                "stage2_us_median": r["stage2"]["median"],
                "ee_mean_us": ee_estimate(r["stage1"]["median"], r["stage2"]["median"]),
                "full_us_median_minus_python_overhead": r["full"]["median"] - po,
                "full_us_median_per_round": [x["full"]["median"] for x in ok],
                "stage1_us_median_per_round": [x["stage1"]["median"] for x in ok],
                "max_abs_diff_vs_keras": max(x[st]["max_abs_diff_vs_keras"] for x in ok
                                             for st in ("full", "stage1", "stage2")),
                "table": r,
            }
        import cv2
        import onnxruntime
        import ai_edge_litert
        out["versions"] = {"opencv": cv2.__version__, "onnxruntime": onnxruntime.__version__,
                           "ai_edge_litert": getattr(ai_edge_litert, "__version__", "2.x")}
    lt_ok = [r for r in lt_runs if "error" not in r]
    if lt_error is None and not lt_ok:
        lt_error = lt_runs[0]["error"] if lt_runs else "no run"
    lt_best = median_round(lt_ok, lambda r: r["full"]["median"]) if lt_ok else None
    if lt_best is None:
        out["litert_c"] = {"error": lt_error}
    else:
        r = lt_best
        out["litert_c"] = {
            "full_us_median": r["full"]["median"],
            "full_us_median_run_only": r["full_run_only"]["median"],
            "batch30_us_per_patch_median": r["batch30_per_patch"]["median"],
            "batch30_us_per_patch_median_run_only": r["batch30_per_patch_run_only"]["median"],
            "overhead_us_median": r["trivial"]["median"],
            "full_us_median_per_round": [x["full"]["median"] for x in lt_ok],
            "batch30_us_per_patch_median_per_round": [x["batch30_per_patch"]["median"] for x in lt_ok],
            "max_abs_diff_vs_keras": max(r["full_max_abs_diff_vs_keras"], r["batch30_max_abs_diff_vs_keras"]),
            "process_threads_after_compile": r["process_threads_after_compile"],
            "api": "LiteRT CompiledModel C API (libLiteRt.so of ai-edge-litert), CPU/XNNPACK, "
                   "cpu_options num_threads = 1",
            "input_preparation": "uint8 -> float into LiteRT's input buffer inside the timed call "
                                 "(*_run_only: outside, run alone)",
            "bench_exe": str(lt_exe), "raw": r,
        }
    cand = None
    if args.cand_frames > 0:
        try:
            patches, info = candidate_patches(args.cand_frames, args.cand_seed, Path(lt_tmp.name) / "sim")
            vf = Path(lt_tmp.name) / "candidates.tv"
            write_plain_vectors(vf, patches, md / "test_vectors.bin")
            r = subprocess.run([str(exe), "--stage1", str(md / "ball_stage1.eenn"), "--stage2",
                                str(md / "ball_stage2.eenn"), "--vectors", str(vf), "--measurements", "300"],
                               check=True, capture_output=True, text=True)
            cand = {"info": info, "levels": json.loads(r.stdout)["levels"]}
        except Exception as e:  # noqa: BLE001 - fall back to the test vectors and say why
            cand = {"error": f"{type(e).__name__}: {e}"}
    lt_tmp.cleanup()
    runs = [summarize(r) for r in raw_runs]
    out["rounds"] = args.rounds
    out["ours_full_us_median_per_round"] = [r[best]["full_us_median"] for r in runs]
    out["ours_stage1_us_median_per_round"] = [r[best]["stage1_us_median"] for r in runs]
    ours = median_round(runs, lambda r: r[best]["full_us_median"])
    for lvl, v in ours.items():
        c = cand["levels"].get(lvl) if cand and "levels" in cand else None
        if c is not None:
            inf = cand["info"]
            v["ee_measured_us_mean"] = c["ee_pass_mean"]["median"]
            v["ee_measured_full_pass_us_mean"] = c["full_pass_mean"]["median"]
            v["ee_measured_over_full"] = c["ee_pass_mean"]["median"] / c["full_pass_mean"]["median"]
            v["ee_measured_exit_rate"] = c["exit_rate"]
            v["ee_measured_source"] = (f"{inf['candidates']} real candidates of {inf['frames']} simulator frames "
                                       f"(seed {inf['seed']}, both cameras) with their real exit decisions, each "
                                       "timed in 7 rounds, median per candidate, mean over candidates "
                                       "(a separate cnn_bench run; ee_measured_over_full from that run)")
        else:
            v["ee_measured_us_mean"] = v["ee_mean_testvectors_us"]
            v["ee_measured_over_full"] = v["ee_mean_testvectors_us"] / v["full_pass_mean_us"]
            v["ee_measured_source"] = ("test-vector patches (the export's validation patches) with their real "
                                       "exit decisions, each timed in 7 rounds, median per patch, mean over "
                                       "patches; not simulator candidates"
                                       + (f" ({cand['error']})" if cand and "error" in cand else ""))
        if lt_best is not None and lvl in lt_best.get("ours_batch30_per_patch", {}):
            v["batch30_us_per_patch_median"] = lt_best["ours_batch30_per_patch"][lvl]["median"]
            v["batch30_note"] = ("the engine's batch call (stage1Batch of 30 patches, then stage2 of each) per "
                                 "call, / 30")
        if lt_best is not None and lvl in lt_best.get("ours_batch30_consecutive_per_patch", {}):
            v["batch30_consecutive_us_per_patch_median"] = \
                lt_best["ours_batch30_consecutive_per_patch"][lvl]["median"]
    out["ours"] = ours
    out["input_preparation"] = {
        "ours": "uint8 patch, converted inside the timed call",
        "litert_c": "uint8 -> float inside the timed call (full_us_median, batch30_us_per_patch_median); "
                    "outside in *_run_only",
        "litert, onnxruntime, opencv (Python)": "ready float tensor set outside the timed call",
    }
    if not args.skip_peers:
        b = ours[best]
        if "full_us_median" in out.get("litert", {}):
            lt = out["litert"]
            out["speedup_full_vs_litert"] = (lt["full_us_median"] - po) / b["full_us_median"]
            out["speedup_full_vs_litert_raw"] = lt["full_us_median"] / b["full_us_median"]
            out["speedup_stage1_vs_litert"] = (lt["stage1_us_median"] - po) / b["stage1_us_median"]
    b = ours[best]
    if lt_best is not None:
        lc = out["litert_c"]
        out["speedup_full_vs_litert_c"] = lc["full_us_median"] / b["full_us_median"]
        if "batch30_us_per_patch_median" in b:
            out["speedup_batch30_vs_litert_c"] = lc["batch30_us_per_patch_median"] / b["batch30_us_per_patch_median"]
    out["targets"] = {
        "full_le_2.5us": b["full_us_median"] <= 2.5,
        "stage1_le_0.5us": b["stage1_us_median"] <= 0.5,
        "speedup_vs_litert_ge_4": out.get("speedup_full_vs_litert", 0) >= 4,
        "sse42_le_2x_best": ("sse42" in ours and ours["sse42"]["full_us_median"] <= 2 * b["full_us_median"]),
        "stage1_plus_stage2_le_1.05_full": b["stage1_us_median"] + b["stage2_us_median"] <= 1.05 * b["full_us_median"],
        "ee_mean_le_0.65_full": b["ee_mean_us"] <= 0.65 * (b["full_us_median"] if from_validation
                                                           else b["full_pass_mean_us"]),
        "batch30_ge_4x_litert_c": out.get("speedup_batch30_vs_litert_c", 0) >= 4,
        "ee_measured_le_0.6_full": b["ee_measured_over_full"] <= 0.6,
    }
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print_human(out)


def print_human(o):
    print(f"CPU: {o['cpu']}; {o['measurements']} measurements per row; one thread, one patch per call; "
          f"{o['rounds']} interleaved rounds, each runtime from its median round (full pass)")
    print(f"exit rate {o['exit_rate']:.3f} ({o['exit_rate_source']})")
    print(f"python timing overhead per call: {o['python_overhead_us']:.3f} us "
          f"(included in the peers' raw figures); C++ timer overhead {o['ours_timer_overhead_us']:.3f} us\n")
    print(f"{'runtime':<22}{'full':>9}{'stage1':>9}{'stage2':>9}{'EE mean':>9}   (medians, us)")
    for lvl, v in o["ours"].items():
        print(f"{'ours ' + lvl:<22}{v['full_us_median']:>9.3f}{v['stage1_us_median']:>9.3f}"
              f"{v['stage2_us_median']:>9.3f}{v['ee_mean_us']:>9.3f}")
    for p in ("litert", "onnxruntime", "opencv"):
        v = o.get(p)
        if not v:
            continue
        if "error" in v:
            print(f"{p:<22}error: {v['error']}")
            continue
        print(f"{p:<22}{v['full_us_median']:>9.3f}{v['stage1_us_median']:>9.3f}{v['stage2_us_median']:>9.3f}"
              f"{v['ee_mean_us']:>9.3f}   max|diff| vs Keras {v['max_abs_diff_vs_keras']:.1e}")
    lc = o.get("litert_c", {})
    if "error" in lc:
        print(f"{'litert_c':<22}{lc['error']}")
    elif lc:
        print(f"{'litert_c (C API)':<22}{lc['full_us_median']:>9.3f}   batch 30: {lc['batch30_us_per_patch_median']:.3f}"
              f" us/patch; run only {lc['full_us_median_run_only']:.3f} / {lc['batch30_us_per_patch_median_run_only']:.3f};"
              f" per-call overhead (1-element model) {lc['overhead_us_median']:.3f}; threads "
              f"{lc['process_threads_after_compile']}")
    for lvl, v in o["ours"].items():
        if "batch30_us_per_patch_median" in v:
            print(f"{'ours ' + lvl:<22}batch 30 (30 full passes per call): {v['batch30_us_per_patch_median']:.3f} us/patch;"
                  f" EE measured mean {v['ee_measured_us_mean']:.3f} ({v['ee_measured_over_full']:.2f}x its full pass)")
    b = o["ours"][o["best_level"]]
    print(f"EE measured: {b['ee_measured_source']}")
    rounds = [f"ours {' '.join(f'{x:.3f}' for x in o['ours_full_us_median_per_round'])}"]
    rounds += [f"{p} {' '.join(f'{x:.2f}' for x in o[p]['full_us_median_per_round'])}"
               for p in ("litert", "onnxruntime", "opencv") if "full_us_median_per_round" in o.get(p, {})]
    print("full-pass median per round: " + "; ".join(rounds))
    if "speedup_full_vs_litert" in o:
        print(f"\nspeed-up full CNN vs LiteRT (minus Python overhead): {o['speedup_full_vs_litert']:.2f}x "
              f"(raw {o['speedup_full_vs_litert_raw']:.2f}x); stage 1: {o['speedup_stage1_vs_litert']:.2f}x")
    print("\nExecution times like the paper's table (ours, best level "
          f"{o['best_level']}; us, {o['measurements']} measurements):")
    t = o["ours"][o["best_level"]]["table"]
    print(f"{'':<26}{'Mean':>10}{'Std':>10}{'Min':>10}{'Max':>10}{'Median':>10}")
    for label, key in (("Full CNN", "full"), ("Full EE-CNN (st.1+st.2)", "ee_full"), ("Early Exit (stage 1)", "stage1"),
                       ("EE pipeline per patch", "ee_pipeline")):
        s = t[key]
        print(f"{label:<26}{s['mean']:>10.3f}{s['std']:>10.3f}{s['min']:>10.3f}{s['max']:>10.3f}{s['median']:>10.3f}")
    if "litert" in o and "table" in o["litert"]:
        t = o["litert"]["table"]
        print("LiteRT:")
        for label, key in (("Full CNN", "full"), ("Early Exit (stage 1)", "stage1"), ("Stage 2", "stage2")):
            s = t[key]
            print(f"{label:<26}{s['mean']:>10.3f}{s['std']:>10.3f}{s['min']:>10.3f}{s['max']:>10.3f}{s['median']:>10.3f}")
    print("\nTargets (reported, not asserted):")
    for k, v in o["targets"].items():
        print(f"  {k:<36}{'met' if v else 'NOT met'}")


if __name__ == "__main__":
    main()
