"""neat_sane_gathering: Tables 1-4 of the study as this package runs them (objects, sensors,
NEAT's INI, SANE's parameters), read from the task's and the method's own constants.

Written by the trial side (``python -m replication settings neat_sane_gathering``) so the
analysis only reads tables.
"""

from __future__ import annotations

import configparser
from pathlib import Path

import pandas as pd

from replication.algorithms.sane import DEFAULTS as SANE_DEFAULTS
from replication.config import EXPERIMENTS, read_study
from replication.tasks.gathering import sensors as gs
from replication.tasks.gathering.constants import BOX_MASS, BOX_NEEDS, BOX_SIZE, BOX_VALUE, ENVIRONMENTS

STUDY = "neat_sane_gathering"
ENVS = (1, 2, 3)


def settings_tables(ini: Path, sane_params: dict,
                    neat_threshold: dict | None = None) -> dict[str, pd.DataFrame]:
    """Tables 1-4 as run: objects, sensors, NEAT (the INI's keys, then Encog's threshold rule
    from the condition's ``encog_threshold``), SANE."""
    t1 = pd.DataFrame([{"environment": e, **{f"{n} (resource/trash)": f"{r}/{t}" for n, (r, t) in
                                             zip(("small", "medium", "large"), ENVIRONMENTS[e])}}
                       for e in ENVS])
    t1b = pd.DataFrame({"object": ["small", "medium", "large"], "side_m": BOX_SIZE, "mass_kg": BOX_MASS,
                        "value": BOX_VALUE, "robots_needed": BOX_NEEDS})
    t2 = pd.DataFrame([
        {"sensor": "infrared", "quantity": 5, "bearing_deg": "+-40, +-140, 180", "fov_rad": gs.IR_FOV,
         "range_m": f"0-{gs.IR_RANGE}", "rays": gs.RAYS["ir"]},
        {"sensor": "ultrasonic", "quantity": 3, "bearing_deg": "0, +-90", "fov_rad": gs.US_FOV,
         "range_m": f"{gs.US_MIN}-{gs.US_RANGE}", "rays": gs.RAYS["us"]},
        {"sensor": "colour", "quantity": 1, "bearing_deg": "15", "fov_rad": gs.COLOUR_FOV,
         "range_m": f"0-{gs.COLOUR_RANGE}", "rays": gs.RAYS["colour"]},
        {"sensor": "camera", "quantity": 1, "bearing_deg": "-15", "fov_rad": gs.CAMERA_FOV,
         "range_m": f"0-{gs.CAMERA_RANGE}", "rays": 0},
        {"sensor": "home floor", "quantity": 1, "bearing_deg": "0 (0.95 r)", "fov_rad": 0.0,
         "range_m": "contact", "rays": 0}])
    parser = configparser.ConfigParser(interpolation=None)
    parser.read(ini)
    t3 = pd.DataFrame([{"section": s, "key": k, "value": v} for s in parser.sections()
                       for k, v in parser.items(s)]
                      + [{"section": "encog_threshold", "key": k, "value": str(v)}
                         for k, v in (neat_threshold or {}).items()])
    t4 = pd.DataFrame([{"parameter": k, "value": v} for k, v in sane_params.items()])
    return {"table1_objects": t1, "table1_object_physics": t1b, "table2_sensors": t2,
            "table3_neat": t3, "table4_sane": t4}


def tables() -> dict[str, pd.DataFrame]:
    """The settings tables of the study's config."""
    conds = read_study(STUDY)["conditions"]
    sane_params = {**SANE_DEFAULTS, **conds.get("sane_env1", {}).get("method_params", {})}
    neat_threshold = conds.get("neat_env1", {}).get("method_params", {}).get("encog_threshold")
    return settings_tables(EXPERIMENTS / STUDY / "neat-gathering.ini", sane_params, neat_threshold)
