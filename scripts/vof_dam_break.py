#!/usr/bin/python3
"""An independent solution of the 2D dam break of docs/validation.md with a volume-of-fluid code.

OpenFOAM's interFoam (Debian package `openfoam`, v1912; Weller's algebraic VOF with MULES
interface compression, incompressible two-phase Navier-Stokes, PIMPLE) on the column of
`dam_break_2d`: water L = 0.146 m wide and 2L high at the left wall of a 4L x 3L tank, released at
t = 0, no-slip walls, the top open to the atmosphere, air above the water. Uniform square cells,
N per L. The front is where the connected water of the floor's cell row ends (alpha = 0.5,
linear between cell centres), the residual height the same up the left wall's cell column (the
VOF counterparts of the particle probes, which follow connected particles); both are written to CSV in Martin & Moyce's
dimensionless form, Z = x / L against T = t sqrt(2 g / L) and H = eta / (2 L) against
tau = t sqrt(g / L).

    apt-get install openfoam
    /usr/bin/python3 scripts/vof_dam_break.py --cells-per-L 20 40 80 \
        --data tests/data/vof_interfoam_dam_break_2d.csv

The cases stay in out/vof/dam_break_2d-n<N>/ (a finished case is read, not run again); the case at
80 cells per L takes about 40 minutes on one core.

The curves serve as the converged answer of the incompressible equations for the column
(docs/validation.md, "The converged answer"), which the experiment's gate delays.
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys

L = 0.146  # column width [m] (DamBreakParameters::column_width)
G = 9.81
RHO_WATER, NU_WATER = 1000.0, 1.0e-6
RHO_AIR, NU_AIR = 1.0, 1.48e-5
SIGMA = 0.07  # surface tension of water against air [N/m]
END_TIME = 0.3
WRITE_INTERVAL = 0.005

HEADER = """FoamFile
{{
    version 2.0;
    format ascii;
    class {cls};
    location "{location}";
    object {name};
}}
"""


def write(case, relative, cls, text):
    path = os.path.join(case, relative)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    location, name = os.path.split(relative)
    with open(path, "w") as f:
        f.write(HEADER.format(cls=cls, location=location, name=name))
        f.write(text)


def write_case(case, n, max_courant):
    nx, ny = 4 * n, 3 * n
    w, h, d = 4 * L, 3 * L, L / n
    write(case, "system/blockMeshDict", "dictionary", f"""
convertToMeters 1;
vertices
(
    (0 0 0) ({w} 0 0) ({w} {h} 0) (0 {h} 0)
    (0 0 {d}) ({w} 0 {d}) ({w} {h} {d}) (0 {h} {d})
);
blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} 1) simpleGrading (1 1 1) );
edges ();
boundary
(
    walls {{ type wall; faces ( (0 4 7 3) (1 2 6 5) (0 1 5 4) ); }}
    atmosphere {{ type patch; faces ( (3 7 6 2) ); }}
    frontAndBack {{ type empty; faces ( (0 3 2 1) (4 5 6 7) ); }}
);
mergePatchPairs ();
""")
    write(case, "system/controlDict", "dictionary", f"""
application interFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime {END_TIME};
deltaT 1e-5;
writeControl adjustableRunTime;
writeInterval {WRITE_INTERVAL};
purgeWrite 0;
writeFormat ascii;
writePrecision 8;
writeCompression off;
timeFormat general;
timePrecision 6;
runTimeModifiable no;
adjustTimeStep yes;
maxCo {max_courant};
maxAlphaCo {max_courant};
maxDeltaT 1;
""")
    write(case, "system/fvSchemes", "dictionary", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U) Gauss linearUpwind grad(U);
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    write(case, "system/fvSolution", "dictionary", """
solvers
{
    "alpha.water.*"
    {
        nAlphaCorr 2; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes; nLimiterIter 3;
        solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0;
    }
    "pcorr.*" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }
    p_rgh { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.05; }
    p_rghFinal { $p_rgh; relTol 0; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
PIMPLE { momentumPredictor no; nOuterCorrectors 1; nCorrectors 3; nNonOrthogonalCorrectors 0; }
relaxationFactors { equations { ".*" 1; } }
""")
    write(case, "system/setFieldsDict", "dictionary", f"""
defaultFieldValues ( volScalarFieldValue alpha.water 0 );
regions ( boxToCell {{ box (-1 -1 -1) ({L} {2 * L} 1); fieldValues ( volScalarFieldValue alpha.water 1 ); }} );
""")
    write(case, "constant/transportProperties", "dictionary", f"""
phases (water air);
water {{ transportModel Newtonian; nu {NU_WATER}; rho {RHO_WATER}; }}
air {{ transportModel Newtonian; nu {NU_AIR}; rho {RHO_AIR}; }}
sigma {SIGMA};
""")
    write(case, "constant/g", "uniformDimensionedVectorField", f"""
dimensions [0 1 -2 0 0 0 0];
value (0 {-G} 0);
""")
    write(case, "constant/turbulenceProperties", "dictionary", "simulationType laminar;\n")
    write(case, "0/U", "volVectorField", """
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    walls { type noSlip; }
    atmosphere { type pressureInletOutletVelocity; value uniform (0 0 0); }
    frontAndBack { type empty; }
}
""")
    write(case, "0/p_rgh", "volScalarField", """
dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls { type fixedFluxPressure; value uniform 0; }
    atmosphere { type totalPressure; p0 uniform 0; }
    frontAndBack { type empty; }
}
""")
    write(case, "0/alpha.water.orig", "volScalarField", """
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls { type zeroGradient; }
    atmosphere { type inletOutlet; inletValue uniform 0; value uniform 0; }
    frontAndBack { type empty; }
}
""")


FOAM_ENVIRONMENT = "/usr/share/openfoam/etc/bashrc"  # Debian's OpenFOAM settings


def run(case, command):
    """One OpenFOAM utility in the case folder, with OpenFOAM's environment, logged."""
    log = os.path.join(case, f"log.{command}")
    with open(log, "w") as f:
        done = subprocess.run(["bash", "-c", f". {FOAM_ENVIRONMENT} >/dev/null 2>&1; {command}"],
                              cwd=case, stdout=f, stderr=subprocess.STDOUT)
    if done.returncode != 0:
        sys.exit(f"{command} failed (exit {done.returncode}): see {log}")


def read_alpha(path, count):
    with open(path) as f:
        text = f.read()
    match = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    if match is None:
        sys.exit(f"{path}: no nonuniform internalField")
    if int(match.group(1)) != count:
        sys.exit(f"{path}: {match.group(1)} cells, expected {count}")
    body = text[match.end():text.index(")", match.end())]
    return [float(v) for v in body.split()]


def crossing(values, d):
    """Where the connected wet run from index 0 ends: the alpha = 0.5 crossing, linear between
    the cell centres of the last cell with alpha >= 0.5 and the next one (0 if the first is dry)."""
    last = -1
    for k, value in enumerate(values):
        if value < 0.5:
            break
        last = k
    if last < 0:
        return 0.0
    if last + 1 == len(values):
        return len(values) * d
    inside, outside = values[last], values[last + 1]
    return (last + 0.5) * d + d * (inside - 0.5) / (inside - outside)


def profiles(case, n):
    """(t, front x, height y) at every written time; cells numbered x fastest, then y."""
    nx, ny, d = 4 * n, 3 * n, L / n
    rows = []
    for entry in os.listdir(case):
        try:
            t = float(entry)
        except ValueError:
            continue
        path = os.path.join(case, entry, "alpha.water")
        if not os.path.exists(path):
            continue
        alpha = read_alpha(path, nx * ny)
        front = crossing(alpha[:nx], d)  # the floor's cell row, from the left wall
        height = crossing(alpha[0::nx], d)  # the left wall's cell column, from the floor
        rows.append((t, front, height))
    rows.sort()
    return rows


DATA_HEADER = """# The 2D dam break of docs/validation.md (column L = 0.146 m wide, 2L high, 4L x 3L tank) solved
# with OpenFOAM v1912 interFoam (Debian package openfoam): algebraic VOF with MULES, laminar,
# water rho 1000 kg/m3 nu 1e-6 m2/s, air rho 1 kg/m3 nu 1.48e-5 m2/s, sigma 0.07 N/m, no-slip
# walls, open top, uniform square cells (cells_per_L per column width), maxCo = maxAlphaCo = {co}.
# Front: the alpha = 0.5 crossing of the connected water in the floor's cell row; height: the same
# up the left wall's cell column. Martin & Moyce's variables: T = t sqrt(2g/L), Z = x/L,
# tau = t sqrt(g/L), H = eta/(2L). Made by: /usr/bin/python3 scripts/vof_dam_break.py
# --cells-per-L {levels} --data tests/data/vof_interfoam_dam_break_2d.csv
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cells-per-L", type=int, nargs="+", default=[40],
                        help="cells per column width L, one case each")
    parser.add_argument("--max-courant", type=float, default=0.25,
                        help="interFoam's maxCo and maxAlphaCo")
    parser.add_argument("--work", default="out/vof", help="folder of the cases")
    parser.add_argument("--data", default="out/vof/vof_dam_break_2d.csv",
                        help="CSV of every case's front and height")
    args = parser.parse_args()
    if not os.path.exists(FOAM_ENVIRONMENT):
        sys.exit(f"{FOAM_ENVIRONMENT} missing: apt-get install openfoam")
    for n in args.cells_per_L:
        if n < 4:
            sys.exit(f"--cells-per-L: {n}: must be at least 4")
    lines = []
    for n in args.cells_per_L:
        case = os.path.join(args.work, f"dam_break_2d-n{n}")
        log = os.path.join(case, "log.interFoam")
        if not os.path.exists(log) or "\nEnd\n" not in open(log).read():
            write_case(case, n, args.max_courant)
            shutil.copy(os.path.join(case, "0/alpha.water.orig"), os.path.join(case, "0/alpha.water"))
            run(case, "blockMesh")
            run(case, "setFields")
            run(case, "interFoam")
        for t, front, height in profiles(case, n):
            lines.append(f"{n},{t:.6g},{t * math.sqrt(2 * G / L):.6g},{front / L:.6g},"
                         f"{t * math.sqrt(G / L):.6g},{height / (2 * L):.6g}\n")
        print(f"{case}: done")
    with open(args.data, "w") as f:
        f.write(DATA_HEADER.format(co=args.max_courant,
                                   levels=" ".join(str(n) for n in args.cells_per_L)))
        f.write("cells_per_L,t,T,Z,tau,H\n")
        f.writelines(lines)
    print(f"{args.data}: {len(lines)} rows")


if __name__ == "__main__":
    main()
