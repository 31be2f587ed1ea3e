/*---------------------------------------------------------------------------*\
Application
    sphFoam

Description
    Weakly-compressible multiphase SPH solver (Chaussonnet, Braun, Dauch et al.,
    virtual spray test-rig): summation density, per-phase Cole/Tait equation of
    state, pressure, Cleary viscosity, gravity, wall particles, periodic
    boundaries, predictor-corrector with the adaptive time step of Eq. 17.
    A single-phase free-surface mode integrates the density with delta-SPH.

    The solver is thin: it creates the run control, the model, the start
    particles, the solver and the function objects, then runs the time loop;
    physics is in src/sph, the run's pieces beside it: the start state
    (solver/startState.H), the step size (timeIntegration/stepSize.H), load
    balancing (parallel/loadBalancer.H), the log (solver/runLog.H) with the time
    per stage (passes/passProfile.H: the loop's stages are timed here, the
    step's in the solver), the written times (solver/timeWriter.H) and
    -postProcess (functionObjects/postProcessRun.H).
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "functionObject.H"
#include "loadBalancer.H"
#include "postProcessOptions.H"
#include "postProcessRun.H"
#include "Pstream.H"
#include "runLog.H"
#include "runTime.H"
#include "sphModel.H"
#include "sphSolver.H"
#include "startState.H"
#include "stepSize.H"
#include "timeWriter.H"

#include <iostream>

using namespace sph;

int main(int argc, char** argv)
try
{
    Pstream::start(argc, argv);
    silenceOtherRanks();
    argList args(argc, argv, "sphFoam", "Weakly-compressible multiphase SPH solver for liquid atomization");
    addPostProcessOptions(args);
    args.parse();
    checkPostProcessOptions(args);
    printBanner(std::cout, args);
    const wallClock clock;

    try
    {
        const auto& caseDir = args.casePath();
        runTime rt(caseDir);
        const sphModel model = sphModel::read(caseDir);
        reportThreads(std::cout);
        checkPostProcessSerial(args);
        parallelSetup ps;
        if (Pstream::parRun()) ps = readParallelSetup(caseDir, model);
        model.report(std::cout);
        if (args.found("postProcess")) return runPostProcess(args, caseDir, rt, model);

        functionObjectList functions(rt.controlDict());
        startState start = readStartState(caseDir, rt, model, ps);
        sphSolver solver(model, start.P);
        startSolver(solver, start, model);
        std::vector<double> boundaryState = solver.boundaryState();
        auto state = [&]() { return runState{caseDir, model, start.P, rt.value(), rt.timeIndex(), boundaryState}; };
        functions.start(state());

        runLog log(clock, model);
        log.start(solver, rt);
        stepSize dt;
        loadBalancer balancer(ps);
        timeWriter writer(caseDir, start.timeName);
        passProfile& prof = solver.profile();    // the loop's stages beside the step's
        while (rt.running())
        {
            const scalar deltaT = prof.time(stage::timeStep, [&] { return dt.next(rt, solver); });
            solver.step(deltaT);
            rt.advance(deltaT);
            solver.setTime(rt.value());
            prof.time(stage::statistics,
                      [&] { solver.checkStability(dt.stable(), dt.reference(), writer.lastWrite()); });
            log.countStep(deltaT, solver);

            prof.time(stage::loadBalance,
                      [&] { balancer.afterStep(log.steps(), rt.timeIndex(), solver, start.P); });
            prof.time(stage::log, [&] { log.step(rt, solver, start.P, dt.limitedBy(), balancer.nBalances()); });
            if (rt.writeTime()) prof.time(stage::output, [&] { writer.write(rt, solver, start.P, start.meta); });
            if (functions.size()) prof.time(stage::functionObjects, [&]
            {
                boundaryState = solver.boundaryState();
                functions.afterStep(state(), rt.writeTime());
            });
        }
        log.summary(solver, functions);
    }
    catch (...)
    {
        return Pstream::fatalExit();
    }
    Pstream::finalize();
    return 0;
}
catch (...)
{
    return Pstream::fatalExit();
}
