"""sph4foam post-processing helpers.

Modules
-------
particles
    Reader for the solver's per-write-time particle files
    (``<case>/<time>/particles.hdf``, VTKHDF 1.0 UnstructuredGrid of vertices)
    and their ``particles.hdf.series`` index.
front
    Surge-front extraction for the dam break: SPH (particles) and VOF
    (interFoam ``alpha.water``). Command line: ``python -m sph4foam.front``.
damBreak
    Comparison of front curves with Martin & Moyce (1952).
    Command line: ``python -m sph4foam.damBreak compare ...``.
droplets
    Reader for the droplets function object's tables (``read_droplet_table``: one
    ``droplets_<timeIndex>.h5`` with CSR particle ids; ``read_droplet_series``:
    ``droplets.dat``). Command line: ``python -m sph4foam.droplets CASE``.
compare
    sphCompare: an SPH case against an interFoam case on the interFoam mesh (L1 of alpha,
    distance of the alpha = 0.5 interfaces, front and column height; ``alphaDiff``
    fields). Measures in ``compareGeometry``, figures in ``comparePlots``. Command
    line: ``bin/sphCompare`` or ``python -m sph4foam.compare``.
dropletsVOF
    SPH droplets (``droplets`` tables) against OpenFOAM's ``regionSizeDistribution``:
    same bins, volume-weighted, N and SMD; the initial column of the VOF case. Command
    line: ``python -m sph4foam.dropletsVOF column|compare``.
common
    The layer the analysis modules share: the command line (``common.cli``: parser,
    the main guard that turns a bad input into one ``error: <what> (<path>): <fix>``
    line and exit status 2, ``InputError``), validation tables (``common.tables``),
    figures (``common.plotting``) and OpenFOAM cell fields (``common.foamfields``: read,
    write atomically, time directories, the cells of a 2D mesh).

Every module with a command line answers ``python -m sph4foam.<module> -h``.
"""

__version__ = "0.1.0"


def __getattr__(name):
    # lazily: `python -m sph4foam.particles` must not find the module imported already
    if name in ("read_particles", "time_series"):
        from . import particles

        return getattr(particles, name)
    raise AttributeError(f"module 'sph4foam' has no attribute {name!r}")


__all__ = ["read_particles", "time_series", "__version__"]
