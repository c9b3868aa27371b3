# A synthetic greenhouse to try the batch workflow on: N simulated plants of mixed species and
# seeds, each scanned once ("day1") by a simulated Kinect v2 on one orbit ring, with ground truth.
#
#   snakemake -s workflow/greenhouse.smk --cores 2 --directory SCANS --config plants=20
#
# config: plants (default 20), views (per scan, default 12), scene (default clutter), ambient
# (indoor or daylight, default indoor), plantrec (the command, default: plantrec on PATH, else this repository's build).
import os
import shutil

SPECIES = ["maize", "pepper", "sorghum", "sugarcane"]
N = int(config.get("plants", 20))
VIEWS = int(config.get("views", 12))
# clutter (pots and boxes on the floor, as in a greenhouse) by default: a pepper alone on a bare
# floor does not register yet (its round pot and smooth leaves fit as well turned; README).
SCENE = str(config.get("scene", "clutter"))
AMBIENT = str(config.get("ambient", "indoor"))
BUILT = os.path.join(os.path.dirname(workflow.basedir), "build", "cli", "plantrec")
PLANTREC = str(config.get("plantrec", "plantrec" if shutil.which("plantrec") or not os.path.exists(BUILT) else BUILT))
if "/" in PLANTREC and not os.path.isabs(PLANTREC):  # relative to where snakemake was started
    PLANTREC = os.path.join(os.environ.get("PWD", os.getcwd()), PLANTREC)
PLANTS = {f"plant{i:02d}_{SPECIES[i % len(SPECIES)]}": i for i in range(1, N + 1)}

wildcard_constraints:
    plant="plant[0-9]+_[a-z]+",


rule all:
    input:
        expand("{plant}/day1", plant=PLANTS),


rule simulate:
    output:
        directory("{plant}/day1"),
    log:
        "logs/{plant}.log",
    params:
        species=lambda wildcards: wildcards.plant.split("_")[1],
        seed=lambda wildcards: PLANTS[wildcards.plant],
    shell:
        "{PLANTREC} simulate --species {params.species} --plant-seed {params.seed} --seed {params.seed}"
        " --views {VIEWS} --rings 0.9 --radius 1.4 --scene {SCENE} --ambient {AMBIENT} -o {output:q} > {log:q} 2>&1"
