#include "stepSize.H"
#include "error.H"
#include "sphSolver.H"

namespace sph
{

scalar stepSize::next(const runTime& rt, const sphSolver& solver)
{
    stable_ = solver.stableDeltaT(limiter_);
    const scalar dt = rt.adjustDeltaT(stable_);
    if (!rt.adjustTimeStep() && dt > 1.0001*stable_)
        fatalError(msg() << "Fixed deltaT " << dt << " exceeds the stable time step " << stable_
                   << " (limited by " << limiter_ << "): the run would blow up. Set adjustTimeStep yes "
                   "or deltaT <= " << stable_ << " in system/controlDict", "sphFoam");
    if (first_)
    {
        reference_ = stable_;
        rt.checkWriteInterval(stable_);
        first_ = false;
    }
    limitedBy_ = rt.limitedBy(dt, stable_, limiter_);
    return dt;
}

} // namespace sph
