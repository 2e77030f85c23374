"""finforge: design, evolve, match, export and test robotic-fish caudal fins.

The same C++ libraries as the ``finforge`` command line, so the same numbers:

    import finforge
    d = finforge.Design.from_file("examples/paper_fin.json")
    r = finforge.simulate(d, trajectory=True)      # dict; r["trajectory"] holds numpy arrays
    s = finforge.sweep(d, modulus_range="0.1GPa:3GPa:0.1GPa")
    finforge.evolve("examples/quick.json", out="quick", progress=print)
    finforge.materials.match(design=d, top=3)
    finforge.export(finforge.materials.apply(d, "RGD8520-DM"), out="fin.3mf")
    finforge.trials.plan(["fin.json"], out="trials")

Units are in every name (``steady_speed_cm_s``, ``distance_m``) and in the design file's keys. Bad
input raises ValueError with the command line's message. The GIL is released while C++ runs.
"""

import sys as _sys

from ._core import (Design, __version__, evolve, export, materials, model, simulate, sweep,
                    trials)

# `import finforge.materials` as well as `finforge.materials`.
_sys.modules[__name__ + ".materials"] = materials
_sys.modules[__name__ + ".trials"] = trials

__all__ = ["Design", "simulate", "sweep", "model", "evolve", "materials", "export", "trials",
           "__version__"]
