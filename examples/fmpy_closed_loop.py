"""Drop PgnnController.fmu next to a plant in fmpy: the sampled-data loop of the paper,
stepped at 1e-4 s (read the plant's y, give it to the controller, read u, give it to the
plant, step both), and the tracking error it gives.

    cargo xtask fmu
    .venv/bin/python examples/fmpy_closed_loop.py [target/fmu/PgnnController.fmu] [trajectory]

Any controller FMU works, e.g. one trained by `pgnn reproduce`:
out/reproduce/fmus/PgnnController-pgnn2-n2-relu.fmu (its shipped model is the default).
"""

import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

H = 1e-4


def open_slave(path, name, start):
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    types = {v.name: v.type for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    variables = {v.name: v for v in md.modelVariables}
    for key, value in start.items():
        if types[key] == "Enumeration":
            # Set with fmi2SetInteger as the item's value (feedforward, trajectory).
            (value,) = [int(i.value) for i in variables[key].declaredType.items if i.name == value]
        (s.setString if types[key] == "String" else s.setReal if types[key] == "Real" else s.setInteger)([vr[key]], [value])
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, vr


def main():
    controller_fmu = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/PgnnController.fmu"
    trajectory = sys.argv[2] if len(sys.argv) > 2 else "nominal"
    steps = {"nominal": 39_340, "fast": 8_872, "slow": 159_460}[trajectory]
    plant, pv = open_slave("target/fmu/ClmPlant.fmu", "plant", {})
    ctrl, cv = open_slave(controller_fmu, "controller", {"trajectory": trajectory})
    e = np.empty(steps)
    for k in range(steps):
        y = plant.getReal([pv["y"]])[0]
        ctrl.setReal([cv["y"]], [y])
        u, e[k] = ctrl.getReal([cv["u"], cv["e"]])
        plant.setReal([pv["u"]], [u])
        ctrl.doStep(k * H, H)
        plant.doStep(k * H, H)
    for s in (plant, ctrl):
        s.terminate()
        s.freeInstance()
    print(f"{controller_fmu}, {trajectory} reference: MAE {np.mean(np.abs(e)) * 1e6:.3f} um, max |e| {np.max(np.abs(e)) * 1e6:.3f} um")


if __name__ == "__main__":
    main()
