#!/usr/bin/env python3
"""`bondline detect` over a recording against the pipeline benchmarks, in one run.

Writes three recordings with bondline_detect_frames (synthetic: the frame of
perception_bench, the wall from 1 to 2 m; bridge: the simulated camera where
rendered_perception_bench's frame is taken from, new noise every exposure;
bridge-pass: that camera flying past the blob, so the view changes), runs
`bondline detect --frames` on each (--repeat times, each a new process: a cold
first frame, then warm ones), then the two benchmarks of the same pipeline on
the same kind of frame, and bondline_recording_bench on the same recording
(mode 0: the pipeline hot on these very frames, the reference; modes 1-3: why
the command reads frames as it does), and prints two tables. Everything runs under
`taskset -c CPU` (one core, as docs/BENCHMARKS.md's perception figures).

  python3 bench/detect_sequence_bench.py [--build build] [--frames 100] [--repeat 3] [--cpu 0] [--read-ahead 1,16]

--read-ahead: the command's values compared (1: each frame decoded right
before its detection; 16, the default: sixteen decoded, then detected back to back).

Also checks every frame's blob against the recording's truth (the largest
blob's position_m; the worst error is printed) so that a fast wrong answer
does not pass for a figure.
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile


RECORDING_MODES = {
    0: "hot: each frame 8 times in a row, the last 7 timed",
    1: "each frame decoded right before its detection",
    2: "16 decoded, detected where decoded",
    3: "16 decoded, each staged just before (the command's default)",
}


def run(command, **kwargs):
    return subprocess.run(command, check=True, capture_output=True, text=True, **kwargs)


def pinned(cpu, command):
    return ["taskset", "-c", str(cpu)] + command


def detect_recording(build, cpu, folder, read_ahead):
    out = os.path.join(folder, "detections.jsonl")
    run(pinned(cpu, [os.path.join(build, "bondline"), "detect", "--frames", folder,
                     "--intrinsics", os.path.join(folder, "intrinsics.json"), "--output", out,
                     "--read-ahead", str(read_ahead)]))
    with open(out) as lines:
        records = [json.loads(line) for line in lines]
    return records[:-1], records[-1]["summary"]


def worst_error_mm(folder, frames):
    truth = {}
    with open(os.path.join(folder, "truth.csv")) as table:
        for row in csv.DictReader(table):
            truth[row["frame"]] = (float(row["x_m"]), float(row["y_m"]), float(row["z_m"]))
    worst = 0.0
    missed = 0
    for frame in frames:
        if not frame["blobs"]:
            missed += 1
            continue
        position = frame["blobs"][0]["position_m"]
        worst = max(worst, 1e3 * math.dist(position, truth[frame["frame"]]))
    return worst, missed


def benchmark(build, cpu, binary, name_filter, extra=()):
    """One repetition: the benchmark's wall and CPU time per iteration, ms."""
    result = run(pinned(cpu, [os.path.join(build, binary), "--benchmark_filter=" + name_filter,
                              "--benchmark_format=json"] + list(extra)))
    rows = [row for row in json.loads(result.stdout)["benchmarks"] if row.get("run_type") == "iteration"]
    scale = {"us": 1e-3, "ms": 1.0, "ns": 1e-6}[rows[0]["time_unit"]]
    return {"name": rows[0]["run_name"], "real_ms": rows[0]["real_time"] * scale, "cpu_ms": rows[0]["cpu_time"] * scale}


def single_frame_ms(build, cpu, folder, repeat):
    """The one-frame form on the recording's first pair: what a frame cost before (cold, every time)."""
    with open(os.path.join(folder, "intrinsics.json")) as file:
        k = json.load(file)
    times = []
    for _ in range(repeat):
        result = run(pinned(cpu, [os.path.join(build, "bondline"), "detect",
                                  "--color", os.path.join(folder, "000000_color.png"),
                                  "--depth", os.path.join(folder, "000000_depth.png"),
                                  "--fx", str(k["fx"]), "--fy", str(k["fy"]), "--cx", str(k["cx"]), "--cy", str(k["cy"])]))
        times.append(json.loads(result.stdout)["time_ms"])
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cpu", type=int, default=0)
    parser.add_argument("--read-ahead", default="1,16", help="the command's --read-ahead values to compare")
    options = parser.parse_args()
    read_aheads = [int(value) for value in options.read_ahead.split(",")]

    scenes = {
        "synthetic": ("bondline_perception_bench", "BM_PerceptionFrame/150$"),
        "bridge": ("bondline_rendered_perception_bench", "BM_PipelineOnRenderedFrame/150$"),
        "bridge-pass": ("bondline_rendered_perception_bench", "BM_PipelineOnRenderedFrame/150$"),
    }
    # Per repeat: the command (each --read-ahead), the pipeline benchmark of one
    # frame of the kind, and bondline_recording_bench's modes on the same recording.
    summaries = {(scene, read_ahead): [] for scene in scenes for read_ahead in read_aheads}
    benches = {scene: [] for scene in scenes}
    modes = {(scene, mode): [] for scene in scenes for mode in RECORDING_MODES}
    accuracy = {scene: [0.0, 0] for scene in scenes}
    singles = {}
    with tempfile.TemporaryDirectory(prefix="detect-sequence-") as work:
        for scene in scenes:
            run([os.path.join(options.build, "bondline_detect_frames"), "--out", os.path.join(work, scene),
                 "--frames", str(options.frames), "--scene", scene])
        # Interleaved, so that a change in the machine's load falls on every
        # figure alike, and each ratio is taken within one repeat.
        for _ in range(options.repeat):
            for scene, (binary, name_filter) in scenes.items():
                folder = os.path.join(work, scene)
                for read_ahead in read_aheads:
                    frames, summary = detect_recording(options.build, options.cpu, folder, read_ahead)
                    summaries[(scene, read_ahead)].append(summary)
                    error, misses = worst_error_mm(folder, frames)
                    accuracy[scene][0] = max(accuracy[scene][0], error)
                    accuracy[scene][1] += misses
                benches[scene].append(benchmark(options.build, options.cpu, binary, name_filter))
                for mode in RECORDING_MODES:
                    modes[(scene, mode)].append(benchmark(options.build, options.cpu, "bondline_recording_bench",
                                                          "BM_RecordingFrame/%d/" % mode, ["--recording=" + folder]))
        for scene in scenes:
            singles[scene] = single_frame_ms(options.build, options.cpu, os.path.join(work, scene), options.repeat)

    def spread(values):
        values = sorted(values)
        if len(values) == 1:
            return "%.3f" % values[0]
        return "%.3f (%.3f–%.3f)" % (statistics.median(values), values[0], values[-1])

    print("frames per recording: %d, repeats: %d, pinned to CPU %d; medians of the repeats (range in brackets);"
          % (options.frames, options.repeat, options.cpu))
    print("ratios within each repeat. Reference: bondline_recording_bench mode 0, the pipeline hot on the same frames.")
    print()
    print("| recording | read-ahead | cold first frame ms (CPU ms) | warm median ms | warm p90 ms | warm median CPU ms "
          "| warm p90 CPU ms | read median ms | reference CPU ms | warm CPU / reference | one-frame benchmark CPU ms "
          "| warm CPU / it | one-frame command ms | worst position error mm | frames without blob |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for scene in scenes:
        for read_ahead in read_aheads:
            runs = summaries[(scene, read_ahead)]
            column = lambda key: spread([summary[key] for summary in runs])
            hot = modes[(scene, 0)]
            bench = benches[scene]
            print("| %s | %d | %s (%s) | %s | %s | %s | %s | %s | %s | %s | %s %s | %s | %.2f | %.2f | %d |" % (
                scene, read_ahead, column("cold_ms"), column("cold_cpu_ms"), column("warm_median_ms"),
                column("warm_p90_ms"), column("warm_cpu_median_ms"), column("warm_cpu_p90_ms"),
                column("read_median_ms"), spread([row["cpu_ms"] for row in hot]),
                spread([s["warm_cpu_median_ms"] / h["cpu_ms"] for s, h in zip(runs, hot)]), bench[0]["name"],
                spread([row["cpu_ms"] for row in bench]),
                spread([s["warm_cpu_median_ms"] / b["cpu_ms"] for s, b in zip(runs, bench)]),
                singles[scene], accuracy[scene][0], accuracy[scene][1]))
    print()
    print("Why (bondline_recording_bench on each recording; CPU ms per detection, ratio to mode 0 within each repeat):")
    print("| recording | mode | what | CPU ms | / mode 0 |")
    print("|---|---|---|---|---|")
    for scene in scenes:
        for mode, what in RECORDING_MODES.items():
            rows = modes[(scene, mode)]
            ratios = [row["cpu_ms"] / hot["cpu_ms"] for row, hot in zip(rows, modes[(scene, 0)])]
            print("| %s | %d | %s | %s | %s |" % (scene, mode, what, spread([row["cpu_ms"] for row in rows]),
                                                 spread(ratios)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
