#!/usr/bin/env python3
"""Writes the malformed model files of this directory (run it here; they are checked in).

tiny.synergy.json is a valid model, small on purpose (3 joints, 4 signals, 1 source, 8 samples,
1 style), written for these tests; every other file breaks one thing of it. The expected message
of each is checked in tests/core/model/test_model.cpp."""
import copy
import json
import math

tiny = {
    "format": "synergy-model", "version": 1,
    "skeleton": {
        "units": "cm", "up_axis": 1, "frame_time_s": 1 / 120, "hip_height": 90.0,
        "pelvis": "hips", "feet": {"left": "lfoot", "right": "rfoot"},
        "joints": [
            {"name": "hips", "parent": -1, "offset": [0, 90, 0],
             "channels": ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"],
             "end_site": None},
            {"name": "lfoot", "parent": 0, "offset": [10, -90, 0], "channels": [], "end_site": [0, 0, 10]},
            {"name": "rfoot", "parent": 0, "offset": [-10, -90, 0], "channels": [], "end_site": [0, 0, 10]},
        ],
    },
    "signals": [{"name": "hips_r" + a, "kind": "rotation", "joint": "hips", "axis": i} for i, a in enumerate("xyz")]
    + [{"name": "pelvis_height", "kind": "pelvis_height"}],
    "reference_rotations": [[1, 0, 0, 0]],
    "samples": 8,
    "sources": [[round(math.sqrt(2) * math.sin(2 * math.pi * n / 8), 6) for n in range(8)]],
    "delays": [[0.0], [0.1], [-0.1], [0.0]],
    "styles": [{"name": "normal", "files": ["tiny.bvh"], "frequency_hz": 1.0, "speed": 100.0,
                "turn_deg_per_cycle": 0.0, "hip_height": 90.0, "vaf": 0.9,
                "means": [0.0, 0.0, 0.0, 1.0], "weights": [[0.1], [0.05], [0.02], [0.01]]}],
    "vaf": {"model": 0.9, "anechoic": [0.9], "pca": [0.8], "ica": [0.8], "fourier": [0.7]},
    "provenance": {"software": "Synergy Studio", "software_version": "0.1.0", "inputs": [],
                   "iterations": 1,
                   "parameters": {"sources": 1, "samples": 8, "delay_window": 0.5, "seed": 1, "restarts": 1,
                                  "max_iterations": 1, "tolerance": 1e-7, "per_cycle": False}},
}


def write(name, doc):
    with open(name, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def variant(name, change):
    doc = copy.deepcopy(tiny)
    change(doc)
    write(name, doc)


write("tiny.synergy.json", tiny)
text = json.dumps(tiny, indent=1)
for name, cut in [("truncated_skeleton.json", text.index('"joints"') + 20),
                  ("truncated_styles.json", text.index('"weights"') + 15)]:
    with open(name, "w", encoding="utf-8") as f:
        f.write(text[:cut])
variant("wrong_format.json", lambda d: d.update(format="synergy-scenario"))
variant("newer_version.json", lambda d: d.update(version=2))
variant("samples_string.json", lambda d: d.update(samples="8"))
variant("samples_absurd.json", lambda d: d.update(samples=2000000000))
variant("sources_mismatch.json", lambda d: d["sources"][0].pop())
variant("delay_out_of_range.json", lambda d: d["delays"][1].__setitem__(0, 3.5))
variant("frequency_zero.json", lambda d: d["styles"][0].update(frequency_hz=0))
variant("unknown_pelvis.json", lambda d: d["skeleton"].update(pelvis="chest"))
variant("parent_forward.json", lambda d: d["skeleton"]["joints"][1].update(parent=2))
variant("not_unit_quaternion.json", lambda d: d.update(reference_rotations=[[0.5, 0, 0, 0]]))
variant("no_styles.json", lambda d: d.update(styles=[]))
variant("weights_null.json", lambda d: d["styles"][0]["weights"].__setitem__(2, None))
variant("too_many_sources.json", lambda d: d.update(sources=[[0.0] * 8] * 65))
# A joint name that is not UTF-8: JSON text must be, so the parser refuses the file.
with open("non_utf8_name.json", "wb") as f:
    f.write(text.replace('"lfoot"', '"lf\xffoot"', 1).encode("latin-1"))
