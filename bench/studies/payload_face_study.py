#!/usr/bin/env python3
"""Sensor-mount missions over payload mass x face angle, for one bondline build.

Each run is one mission (spray, detect, approach, contact, 300 s cure, detach)
on a face whose outward normal points `angle` degrees below the horizontal:
0 is the pier wall of `bridge_mission`, the others the girder of
`bridge_mission_incline` pitched to that angle (68 there), with the camera and
the nozzle tilted to match. The sensor is a `sensors:` entry of the given mass
with the accelerometer's housing (40 x 40 x 20 mm), so only the mass changes;
`--named` adds the embedded catalog entries by name (tilt_meter: 0.12 kg in
70 x 50 x 35 mm). Prints, per face and sensor: missions completed, bonds
formed, in-plane placement error, the cure's mean force error and the largest
tool force per mission phase (max_impact_by_phase_n).

  bench/studies/payload_face_study.py --binary build/bondline --seeds 3 \\
      --angles 0,30,60,80 --masses 0,0.05,0.12,0.25 --named tilt_meter,strain_gauge

`--payload-compensation` sets the manipulator's
control.contact.payload_compensation; `--arm-payload-keys` writes the mass as
the arm's payload_mass for a build from before the sensor catalog.

Writes each run's scenario and report under --work (default: a temporary
folder) and, with --json, every run's figures.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor


def face_block(angle_deg):
    """World, vehicles' tilted equipment and the mission's place for a face."""
    if angle_deg == 0:
        # The reference bridge's pier wall (face x = 6 m, facing -x).
        return {
            "bridge": "",
            "manipulator": "    start: {position: [0.0, -2.0, 0.0], yaw_deg: 0}\n",
            "sprayer": "    start: {position: [0.0, 2.0, 0.0], yaw_deg: 0}\n",
            "target": [6.0, 0.0, 3.0],
            "normal": [-1.0, 0.0, 0.0],
        }
    delta = math.radians(angle_deg)
    pitch = 90.0 - angle_deg
    normal = [-math.cos(delta), 0.0, -math.sin(delta)]
    centre = [1.0, 2.5, 7.6]
    half_depth = 0.3
    target = [centre[i] + half_depth * normal[i] for i in range(3)]
    bridge = (
        "  bridge:\n"
        "    - {name: deck, center: [0.0, 0.0, 8.4], size: [20.0, 8.0, 0.8]}\n"
        f"    - {{name: girder, center: [{centre[0]}, {centre[1]}, {centre[2]}], size: [3.0, 0.8, 0.6], "
        f"rpy_deg: [0, {pitch:.6g}, 0], stiffness: 2.0e5, damping: 2.0e3, friction: 0.6}}\n"
    )
    return {
        "bridge": bridge,
        "manipulator": "    start: {position: [-3.0, 2.5, 0.0], yaw_deg: 0}\n"
        f"    camera: {{rpy: [0.0, {-delta:.6f}, 0.0]}}\n",
        "sprayer": "    start: {position: [-3.0, -1.0, 0.0], yaw_deg: 0}\n"
        f"    sprayer: {{nozzle_direction: [{math.cos(delta):.6f}, 0.0, {math.sin(delta):.6f}]}}\n",
        "target": target,
        "normal": normal,
    }


def scenario_text(angle_deg, sensor, seed, arm_payload_keys=False, payload_compensation=False):
    face = face_block(angle_deg)
    if payload_compensation:
        face = dict(face, manipulator=face["manipulator"] + "    control: {contact: {payload_compensation: true}}\n")
    sensors = ""
    mission_sensor = sensor["name"]
    if arm_payload_keys:
        # A build from before the sensor catalog: the mass is the arm's, the
        # mission's sensor only a label.
        face = dict(face, manipulator=face["manipulator"] + f"    arm: {{payload_mass: {max(sensor['mass_kg'], 1e-6)}}}\n")
        mission_sensor = "accelerometer"
    elif sensor["entry"]:
        sensors = (f"sensors:\n  {sensor['name']}: {{mass_kg: {sensor['mass_kg']}, size_m: [0.04, 0.04, 0.02], "
                   f"description: study payload}}\n")
    vec = lambda v: "[" + ", ".join(f"{x:.6f}" for x in v) + "]"
    return (
        f"scenario: {{name: payload_face_{angle_deg}_{sensor['name']}, seed: {seed}, max_duration_s: 900}}\n"
        "world:\n"
        f"{face['bridge']}"
        "  bond: {required_overlap: 0.5, worklife_s: 600, cure_s: 300, force_min_n: 1.0, force_max_n: 25.0, "
        "max_interruption_s: 10}\n"
        "vehicles:\n"
        "  manipulator:\n    type: manipulator\n"
        f"{face['manipulator']}"
        "  sprayer:\n    type: sprayer\n"
        f"{face['sprayer']}"
        f"{sensors}"
        "missions:\n"
        "  mount:\n"
        f"    target: {vec(face['target'])}\n"
        f"    normal: {vec(face['normal'])}\n"
        "    force_n: 5.0\n    cure_s: 300\n    worklife_s: 600\n"
        f"    sensor: {mission_sensor}\n"
        "    spray_duration_s: 4\n    sprayer: sprayer\n    manipulator: manipulator\n"
    )


def run(job):
    binary, angle, sensor, seed, folder, arm_payload_keys, payload_compensation = job
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "scenario.yaml")
    with open(path, "w") as file:
        file.write(scenario_text(angle, sensor, seed, arm_payload_keys, payload_compensation))
    report_path = os.path.join(folder, "report.json")
    completed = subprocess.run([binary, "run", path, "--quiet", "--no-plots", "--out", folder, "--report", report_path],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        with open(report_path) as file:
            report = json.load(file)
    except (OSError, ValueError):
        return angle, sensor["name"], seed, {"error": completed.stderr.strip()[-300:]}
    mission = (report.get("missions") or [{}])[0]
    return angle, sensor["name"], seed, {
        "outcome": mission.get("outcome"),
        "reason": mission.get("reason"),
        "bond": mission.get("bond"),
        "placement_mm": 1000.0 * mission["placement_error_m"] if mission.get("sensor_position_m") else None,
        "force_error_pct": mission.get("cure", {}).get("force_error_pct") if mission.get("cure", {}).get("cure_s") else None,
        "impact": mission.get("max_impact_by_phase_n"),
        "real_time_factor": report.get("real_time_factor"),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default="build/bondline")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--angles", default="0,30,60,80")
    parser.add_argument("--masses", default="0,0.05,0.12,0.25")
    parser.add_argument("--named", default="", help="catalog names to run as they are, e.g. tilt_meter,strain_gauge")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--work", default=None)
    parser.add_argument("--json", default=None)
    parser.add_argument("--arm-payload-keys", action="store_true",
                        help="for a build before the sensor catalog: the mass as arm.payload_mass (no --named)")
    parser.add_argument("--payload-compensation", action="store_true",
                        help="set the manipulator's control.contact.payload_compensation")
    arguments = parser.parse_args()
    work = arguments.work or tempfile.mkdtemp(prefix="bondline-payload-face-")
    sensors = [{"name": f"payload_{int(round(float(m) * 1000))}g", "mass_kg": float(m), "entry": True}
               for m in arguments.masses.split(",") if m]
    sensors += [{"name": name, "mass_kg": None, "entry": False} for name in arguments.named.split(",") if name]
    angles = [int(a) for a in arguments.angles.split(",")]
    jobs = []
    for angle in angles:
        for sensor in sensors:
            for seed in range(arguments.first_seed, arguments.first_seed + arguments.seeds):
                jobs.append((arguments.binary, angle, sensor, seed,
                             os.path.join(work, f"{angle}deg", sensor["name"], str(seed)), arguments.arm_payload_keys,
                             arguments.payload_compensation))
    results = []
    with ThreadPoolExecutor(arguments.jobs) as pool:
        for done, result in enumerate(pool.map(run, jobs), start=1):
            results.append(result)
            print(f"\r{done}/{len(jobs)} runs", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)

    print("| face | sensor | completed | bond formed | placement mm (mean, max) | cure force error % (mean) |"
          " max impact N: approach / contact / cure / detach | failures |")
    print("|---|---|---|---|---|---|---|---|")
    for angle in angles:
        for sensor in sensors:
            runs = [r for a, s, _, r in results if a == angle and s == sensor["name"]]
            ok = sum(1 for r in runs if r.get("outcome") == "completed")
            formed = sum(1 for r in runs if r.get("bond") == "formed")
            placements = [r["placement_mm"] for r in runs if r.get("placement_mm") is not None]
            errors = [r["force_error_pct"] for r in runs if r.get("force_error_pct") is not None]
            impacts = [r["impact"] for r in runs if r.get("impact")]
            peak = lambda key: max(i[key] for i in impacts) if impacts else float("nan")
            failures = "; ".join(sorted({(r.get("reason") or r.get("error") or "")[:90] for r in runs
                                         if r.get("outcome") != "completed"}))
            place = f"{statistics.fmean(placements):.1f}, {max(placements):.1f}" if placements else "-"
            error = f"{statistics.fmean(errors):+.2f}" if errors else "-"
            print(f"| {angle}° | {sensor['name']} | {ok}/{len(runs)} | {formed}/{len(runs)} | {place} | {error} | "
                  f"{peak('approach'):.1f} / {peak('contact'):.1f} / {peak('cure'):.1f} / {peak('detach'):.1f} | "
                  f"{failures} |")
    if arguments.json:
        with open(arguments.json, "w") as file:
            json.dump([{"angle_deg": a, "sensor": s, "seed": seed, **r} for a, s, seed, r in results], file, indent=2)
    print(f"\nruns in {work}", file=sys.stderr)


if __name__ == "__main__":
    main()
