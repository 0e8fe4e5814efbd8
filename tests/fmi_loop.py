"""A closed loop of ClmPlant and PgnnController written with fmpy's FMU2Slave: the
sampled-data loop of the paper, Gauss-Seidel at each communication point (read the
plant's y, set it into the controller, read the controller's u, set it into the plant,
step both)."""

from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def enumeration_value(variable, value) -> int:
    """The integer of an Enumeration value given as an item name or a number: FMI 2.0 sets
    Enumerations with fmi2SetInteger, and fmpy's start_values take the integer (fmpy 0.3.32
    calls int() on a name and fails)."""
    if not isinstance(value, str) or value.strip().lstrip("-").isdigit():
        return int(value)
    for item in variable.declaredType.items:
        if item.name == value:
            return int(item.value)
    names = [i.name for i in variable.declaredType.items]
    raise ValueError(f"{value!r} is no item of {variable.name} ({variable.declaredType.name}: {names})")


def start_values(fmu, values: dict) -> dict:
    """`values` for fmpy's simulate_fmu(start_values=...): items of Enumeration variables
    (the controller's feedforward and trajectory) given by name become their integers."""
    variables = {v.name: v for v in read_model_description(str(fmu)).modelVariables}
    return {
        name: enumeration_value(variables[name], value) if variables[name].type == "Enumeration" else value
        for name, value in values.items()
    }


class Slave:
    """One FMU instance with name-based access."""

    def __init__(self, fmu: Path, name: str, start: dict | None = None):
        self.md = read_model_description(str(fmu))
        self.dir = extract(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.s = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.s.instantiate()
        self.s.setupExperiment(startTime=0.0)
        for key, value in (start or {}).items():
            self.set(key, value)
        self.s.enterInitializationMode()
        self.s.exitInitializationMode()

    def set(self, name, value):
        vr, t = [self.vr[name]], self.types[name]
        if t == "Real":
            self.s.setReal(vr, [float(value)])
        elif t == "Integer":
            self.s.setInteger(vr, [int(value)])
        elif t == "Enumeration":
            self.s.setInteger(vr, [enumeration_value(self.variables[name], value)])
        elif t == "Boolean":
            self.s.setBoolean(vr, [bool(value)])
        else:
            self.s.setString(vr, [str(value)])

    def real(self, name):
        return self.s.getReal([self.vr[name]])[0]

    def close(self):
        self.s.terminate()
        self.s.freeInstance()


def closed_loop(plant_fmu, controller_fmu, steps, h=1e-4, controller_start=None, plant_start=None, r_next=None):
    """Runs `steps` communication steps; returns a dict of arrays (time, y, u, u_ff, u_fb, r, e).
    With `r_next` (an array of length steps), the controller's external reference input
    is set to r_next[k] at each point."""
    plant = Slave(plant_fmu, "plant", plant_start)
    ctrl = Slave(controller_fmu, "controller", controller_start)
    out = {k: np.empty(steps) for k in ("time", "y", "u", "u_ff", "u_fb", "r", "e")}
    vy, vu = plant.vr["y"], plant.vr["u"]
    cy, cu, crn = ctrl.vr["y"], ctrl.vr["u"], ctrl.vr["r_next"]
    others = [ctrl.vr[n] for n in ("u_ff", "u_fb", "r", "e")]
    for k in range(steps):
        t = k * h
        y = plant.s.getReal([vy])[0]
        ctrl.s.setReal([cy], [y])
        if r_next is not None:
            ctrl.s.setReal([crn], [float(r_next[k])])
        u = ctrl.s.getReal([cu])[0]
        u_ff, u_fb, r, e = ctrl.s.getReal(others)
        plant.s.setReal([vu], [u])
        ctrl.s.doStep(t, h)
        plant.s.doStep(t, h)
        out["time"][k], out["y"][k], out["u"][k] = t, y, u
        out["u_ff"][k], out["u_fb"][k], out["r"][k], out["e"][k] = u_ff, u_fb, r, e
    plant.close()
    ctrl.close()
    return out
