/*---------------------------------------------------------------------------*\
  sph4foam: function object meshProjection, the particles of each phase
  projected onto an OpenFOAM mesh as volume fields (paper section 2.4, the
  Eulerian projection, Eq. 21 and 22).

Description
    At each of its writes (default: every write time of the SPH run, and its
    start time), the fluid particles (kind fluid; walls and open-boundary
    buffers are left out) of each selected phase give, in every cell c of the
    mesh of meshCase:

        alpha.<phase><suffix>   volume fraction
            deposit   sum_{p in c} V_p / V_c                      (Eq. 21, Omega = 1)
            kernel    sum_p W(x_c - x_p, h) V_p, at the cell centre (no Shepard
                      normalisation: about 1 inside the liquid, smoother than the
                      deposit when the cells are smaller than the kernel)
        U.<phase><suffix>       velocity: mass-weighted mean of the particles
                                in the cell (kernel: weighted by W too); 0 where none

    with V_p = m_p / rho_p (2D: per unit depth, and V_c the cell's area, its
    volume over the thickness of the one-cell-thick mesh). The fields are
    written as OpenFOAM volScalarField / volVectorField (foamFields.H) in

        <meshCase>/<time>/            <time>: this SPH case's time directory name

    so that foamDictionary, postProcess, foamlib and ParaView read them.

    Means (optional 'mean' dictionary): over the samples t_k (the times this
    object writes) in [timeStart, timeEnd], running means written at every
    write from the first sample on (after timeEnd: the final ones):

        alpha.<phase><suffix>Mean   (1/K) sum_k alpha_k                 no weight
        alpha.<phase><suffix>MeanW  (1/K) sum_k sum_{p in c} Omega_pk V_p / V_c
        U.<phase><suffix>Mean       sum_k sum_p m_p u_p / sum_k sum_p m_p
        U.<phase><suffix>MeanW      the same with Omega_pk m_p

    Eq. 22: Omega_pk = C |U_p| dt_k / sqrt(dr dz). Slow particles stay in a
    cell over several correlated samples and would be counted more often than
    fast ones; |U| dt / sqrt(dr dz) is the fraction of the cell a particle
    crosses between samples, so with it each passage of a particle through a
    cell counts about once whatever its speed. sqrt(dr dz) is L_c = sqrt(A_c)
    (2D, axisymmetric: the cell's section) or V_c^(1/3) (3D). C, per phase,
    makes the weights of all the phase's contributions (every cell, every
    sample of the window) sum to their number, Omega's mean is 1:
        C = sum_{k,c} n_kc / sum_{k,c} (sum_{p in c} |U_p| dt_k) / L_c
    so the weighted and unweighted means hold the same total volume, and the
    weight moves it from where the particles were slow to where they were fast.
    (Normalising per cell instead, as the paper's "C ensuring sum Omega_p = 1"
    over dV might be read, would give alphaMeanW = alphaMean identically for
    particles of equal volume: a per-cell constant cancels against the cell's
    own count.) For a blob of uniform speed U_k at sample k this makes
        alphaMeanW_c = sum_k |U_k| dt_k alpha_k,c / sum_k |U_k| dt_k
    (tests/python/test_mesh_projection.py checks it). A phase that did not
    move (no weight) takes Omega = 1. dt_k is the time between sample k and
    the previous one; the first sample takes the second's (with one sample
    only, dt cancels). With the kernel method, f = W counts as a fractional
    particle in n and in the sums.

    Restart: a run's means start again at its start time (they are not part
    of the restart state): the means written by a restarted run cover
    [max(timeStart, restart time), timeEnd]. sphFoam -postProcess over all the
    written times reproduces the means of an uninterrupted run.

    Axisymmetric mode ('axisymmetric' dictionary, 3D cases): particles are
    mapped to (r, z) about the axis onto a planar one-cell-thick mesh with
    x = r >= 0, y = z (meshProjectionSums.H); V_c is the crown volume
    2 pi r_c A_c, and U = (u_r, u_z, u_theta). Deposit only.

    2D cases and the axisymmetric mode need a mesh one cell thick in z (every
    point on its front or back plane): anything else is a FOAM FATAL.

    Parallel: the mesh is read on every rank, each rank sums its particles,
    every sum is exact (exactSums), so the files are the same bit for bit on any
    number of ranks and threads; the master writes. Particles outside the mesh
    (kernel: outside its bounding box) are counted and reported in the log line
    of each write (not an error).

    Every target is checked before the first file of a time is written (an
    existing file of the same name with another class is a FOAM FATAL), and each
    file is written to a temporary and renamed, so nothing is written half.

Usage (system/controlDict)
    functions
    {
        project
        {
            type            meshProjection;
            meshCase        "../interFoam";     // OpenFOAM case with constant/polyMesh
            phases          (water);
            fields          (alpha U);
            method          deposit;            // deposit | kernel
            fieldSuffix     SPH;                // alpha.waterSPH, U.waterSPH
            mean            { timeStart 0.1; timeEnd 0.5; }
            // axisymmetric { origin (0 0 0); axis (0 0 1); }
        }
    }

    | keyword       | description                                         | default        |
    | type          | meshProjection                                      | -              |
    | meshCase      | case holding the mesh, relative to this case        | this case      |
    | phases        | phases to project                                   | all            |
    | fields        | subset of (alpha U)                                 | (alpha U)      |
    | method        | deposit (Eq. 21) or kernel (W at cell centres)      | deposit        |
    | fieldSuffix   | appended to every field name                        | ""             |
    | mean          | { timeStart (0); timeEnd (no end) }: running means  | none           |
    | axisymmetric  | { origin; axis; }: (r, z) projection, crown volumes | none (planar)  |
    | writeControl  | writeTime, timeStep or runTime                      | writeTime      |
    | writeInterval | steps or seconds between writes                     | 1              |
    | enabled       | switch the object off without removing it           | yes            |

    With writeControl timeStep or runTime the time directory is named
    runTime::timeName(t, 10) when the SPH case did not write that time.
\*---------------------------------------------------------------------------*/
#pragma once

#include "functionObject.H"
#include "meshProjectionSums.H"
#include "polyMesh.H"

#include <memory>

namespace sph
{

class meshProjection : public functionObject
{
public:
    meshProjection(const word& name, const dictionary& d);
    void start(const runState& s) override;

protected:
    void write(const runState& s) override;

private:
    //- The running sums of the means, per slot (see the Description)
    struct meanSums
    {
        label K = 0;                                // samples so far
        scalar lastTime = 0;
        std::vector<scalar> V, N, M, wV, wN, wM;    // wX: sum_k dt_k (|u|-weighted sums)_k
        std::vector<Vec3> MU, wMU;
        bool pending = false;                       // the first sample's weighted sums wait for a dt
        projectionSums first;
        void add(const projectionSums& s, scalar time);
    };

    //- One sample: project, update the means, write every field of this time
    void sample(const runState& s);
    //- The means' fields of slot k into the fields to write (Eq. 22)
    void meanFields(std::size_t k, std::vector<scalar>& alpha, std::vector<scalar>& alphaW,
                    std::vector<Vec3>& U, std::vector<Vec3>& UW) const;
    bool inMeanWindow(scalar t) const;

    dictionary dict_;
    word suffix_;
    projectionMethod method_ = projectionMethod::deposit;
    bool alpha_ = true, U_ = true;
    std::vector<word> phases_;               // as given (empty: all)
    bool axisymmetric_ = false;
    Vec3 origin_, axis_{0, 0, 1};
    bool means_ = false;
    scalar timeStart_ = 0, timeEnd_ = 0;

    std::filesystem::path meshCase_;
    std::unique_ptr<foam::polyMesh> mesh_;
    std::unique_ptr<projectionMesh> pm_;
    std::vector<int> phaseSlot_;             // model phase -> slot (-1: not projected)
    std::vector<word> slotPhase_;            // slot -> phase name
    meanSums mean_;
};

} // namespace sph
