/*---------------------------------------------------------------------------*\
  sph4foam: the decomposition of a parallel run, at its start and as the work
  moves (dynamic load balancing).

Description
    readParallelSetup reads system/decomposeParDict (numberOfSubdomains must be
    the run's rank count) and its loadBalancing controls; distribute sends the
    particles of a whole start file, read in one slice per rank, to the ranks
    that own them by the decomposition's cut.

    loadBalancer measures the ranks' work, max/mean of the sum of the particles'
    cost weights (sphSolver::costWeights: 1 + neighbours, whole numbers, so the
    sum is exact and every rank takes the same branch), after the first step
    (the start's cut only counts particles), then every minInterval steps; above
    maxImbalance every rank cuts the gathered positions and weights alike and
    hands the solver the new boxes (the particles migrate at its next
    evaluation), and the log says so in one line.

Usage (system/decomposeParDict)
    loadBalancing { enabled yes; maxImbalance 1.1; minInterval 100; }

    | keyword      | description                                    | default |
    | enabled      | rebalance during the run                       | yes     |
    | maxImbalance | max/mean of the ranks' work that triggers a cut | 1.1     |
    | minInterval  | time steps between two checks                  | 100     |
\*---------------------------------------------------------------------------*/
#pragma once

#include "decomposition.H"
#include "dictionary.H"
#include "particleFields.H"
#include "sphModel.H"

#include <filesystem>
#include <vector>

namespace sph
{

class sphSolver;

//- Load balancing entries of system/decomposeParDict
struct balanceControls
{
    bool enabled = true;
    scalar maxImbalance = 1.1;
    label minInterval = 100;
};

//- A decomposition of the case and its dictionary, in a parallel run
struct parallelSetup
{
    dictionary dict;
    std::filesystem::path file;
    decomposition dec;
    balanceControls balance;
};

//- system/decomposeParDict, checked against the ranks of this run
parallelSetup readParallelSetup(const std::filesystem::path& caseDir, const sphModel& model);

//- The particles of a whole start file, read in one slice per rank, sent to the
//  ranks that own them by the decomposeParDict's cut (fluid and buffers weigh 1,
//  walls 1/4); the boxes of every rank
void distribute(parallelSetup& ps, particleFields& P, std::vector<Vec3>& boxMin, std::vector<Vec3>& boxMax);

class loadBalancer
{
public:
    explicit loadBalancer(parallelSetup& ps) : ps_(ps) {}

    //- After the run's step number 'steps' (time index timeIndex): check, and
    //  rebalance when the work is out of balance
    void afterStep(label steps, label timeIndex, sphSolver& solver, const particleFields& P);

    //- Rebalances so far (the log's Parallel line)
    label nBalances() const { return nBalances_; }

private:
    parallelSetup& ps_;
    label lastCheck_ = 0;
    label nBalances_ = 0;
};

} // namespace sph
