#!/usr/bin/env python3
"""The embedded scenarios' report figures over many seeds, for one or two builds.

Runs each scenario once per seed with every binary given (two at a time, one
per core), reads the run reports and prints, per scenario and figure, the mean
and the range over the seeds for each binary, side by side. The figures are the
ones docs/BENCHMARKS.md states goals for: force error, settling, overshoot,
orientation, placement, the stiffness estimate, detection RMSE and normal
error, tracking, the missions' placement, orientation and cure force, the
real-time factor, and (where the report has it) the agents' tick wall time.

  bench/studies/scenario_seeds.py --binary new=build/bondline --binary old=/path/to/other/bondline \\
      --seeds 10 --scenarios contact_wall,contact_incline68,spray_detect,fly,bridge_mission

A scenario is an embedded name (`bondline config show NAME` gives its YAML)
or a YAML file; its seed is replaced, nothing else. Writes the reports under
--work (default: a temporary folder) and a JSON summary with --json.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor


def contact(report):
    return report.get("contact") if report.get("contact", {}).get("contact_made") else None


def stiffness_covered(c):
    lower = c.get("stiffness_lower_bound_n_per_m") or 0.0
    upper = c.get("stiffness_upper_bound_n_per_m")
    upper = float("inf") if upper is None else upper
    return 1.0 if lower <= c["stiffness_effective_n_per_m"] <= upper else 0.0


def first_mission(report):
    missions = report.get("missions") or []
    return missions[0] if missions else None


def tick(report, key):
    values = [v["agent_tick_wall_us"][key] for v in report.get("vehicles", []) if "agent_tick_wall_us" in v]
    return max(values) if values else None


# figure name -> function of a report (None: not measured in this run)
FIGURES = {
    "completed": lambda r: 1.0 if r.get("outcome") == "completed" else 0.0,
    "force_error_pct": lambda r: contact(r) and contact(r)["force_mean_error_pct"],
    "settling_s": lambda r: contact(r) and contact(r)["settling_time_s"],
    "overshoot_pct": lambda r: contact(r) and contact(r)["overshoot_pct"],
    "orientation_dot": lambda r: contact(r) and contact(r)["orientation_dot"],
    "placement_mm": lambda r: contact(r) and 1000.0 * contact(r)["contact_point_error_m"],
    "stiffness_interval_holds": lambda r: contact(r) and stiffness_covered(contact(r)),
    "detection_rmse_mm": lambda r: r.get("detection") and r["detection"]["rmse_m"] and 1000.0 * r["detection"]["rmse_m"],
    "normal_error_deg": lambda r: r.get("detection") and r["detection"]["normal_error_deg"],
    "tracking_rms_m": lambda r: None if r.get("missions") else max(v["tracking_rms_m"] for v in r["vehicles"]),
    "mission_placement_mm": lambda r: first_mission(r) and 1000.0 * first_mission(r)["placement_error_m"],
    "mission_orientation_dot": lambda r: first_mission(r) and first_mission(r)["orientation_dot"],
    "cure_force_mean_n": lambda r: first_mission(r) and first_mission(r)["cure"]["force_mean_n"],
    "cure_force_std_n": lambda r: first_mission(r) and first_mission(r)["cure"]["force_std_n"],
    "real_time_factor": lambda r: r["real_time_factor"],
    "tick_p99_us": lambda r: tick(r, "p99"),
    "tick_max_us": lambda r: tick(r, "max"),
}


def scenario_yaml(binary, scenario):
    if os.path.exists(scenario):
        with open(scenario) as file:
            return file.read()
    return subprocess.run([binary, "config", "show", scenario], check=True, capture_output=True, text=True).stdout


def run(job):
    label, binary, name, text, seed, folder = job
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "scenario.yaml")
    with open(path, "w") as file:
        file.write(re.sub(r"(\n\s*seed:\s*)\d+", lambda m: m.group(1) + str(seed), text, count=1))
    report_path = os.path.join(folder, "report.json")
    subprocess.run([binary, "run", path, "--report", report_path], stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    try:
        with open(report_path) as file:
            return label, name, seed, json.load(file)
    except (OSError, ValueError):
        return label, name, seed, {"outcome": "crashed", "vehicles": [], "real_time_factor": 0.0}


def summary(values):
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"mean": statistics.fmean(values), "min": min(values), "max": max(values), "runs": len(values)}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", action="append", required=True, help="LABEL=PATH of a bondline executable")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--scenarios", default="contact_wall,contact_incline68,spray_detect,fly,bridge_mission")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--work", default=None)
    parser.add_argument("--json", default=None)
    arguments = parser.parse_args()
    binaries = [b.split("=", 1) for b in arguments.binary]
    work = arguments.work or tempfile.mkdtemp(prefix="bondline-seeds-")
    seeds = range(arguments.first_seed, arguments.first_seed + arguments.seeds)
    jobs = []
    for name in arguments.scenarios.split(","):
        for label, binary in binaries:
            text = scenario_yaml(binary, name)
            for seed in seeds:
                jobs.append((label, binary, name, text, seed, os.path.join(work, label, os.path.basename(name), str(seed))))
    done = 0
    results = []
    with ThreadPoolExecutor(arguments.jobs) as pool:
        for result in pool.map(run, jobs):
            results.append(result)
            done += 1
            print(f"\r{done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    table = {}
    for label, name, seed, report in results:
        for figure, measure in FIGURES.items():
            try:
                value = measure(report)
            except (KeyError, TypeError):
                value = None
            table.setdefault(name, {}).setdefault(figure, {}).setdefault(label, []).append(value)
    output = {}
    for name, figures in table.items():
        print(f"\n{name} ({arguments.seeds} seeds from {arguments.first_seed})")
        for figure, by_label in figures.items():
            line = {label: summary(values) for label, values in by_label.items()}
            if all(value is None for value in line.values()):
                continue
            output.setdefault(name, {})[figure] = line
            cells = []
            for label, _ in binaries:
                s = line.get(label)
                cells.append(f"{label} " + ("-" if s is None else f"{s['mean']:.4g} [{s['min']:.4g}, {s['max']:.4g}]"))
            print(f"  {figure:26s} " + "   ".join(cells))
    if arguments.json:
        with open(arguments.json, "w") as file:
            json.dump(output, file, indent=2)
    print(f"\nreports in {work}", file=sys.stderr)


if __name__ == "__main__":
    main()
