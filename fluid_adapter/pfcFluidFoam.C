/*---------------------------------------------------------------------------*\
pfcFluidFoam: the fluid participant of pfc. An OpenFOAM (v1912) application,
built against Debian's OpenFOAM libraries (OpenFOAM itself unmodified), that
solves the volume-averaged incompressible Navier-Stokes equations of model A
(He, Bayly & Hassanpour eqs. 1-2) with PIMPLE on the case's own mesh, and
couples to the DEM through the pfc coupler (the fields: protocols/fields.md,
in code pfc/protocol/fields.hpp):
  receives  particle_state  [N, 9]  (tag, x, v, radius, density)
            body_kinematics [13] (pose and velocity of a moving body)
  sends     particle_forces [N, 3]  (drag + pressure gradient, or pressure
            gradient only with particle_drag_implicit [N, 4] = Ksl, uf)
            particle_removals [M] (tags of particles outside the mesh, with
            outsideParticles remove)
            body_traction [6] (force and torque of the fluid on the body)
Configuration: constant/couplingProperties (dragLaw, voidFractionModel,
solidFractionMax, coupling explicit|implicit, outsideParticles warn|ignore|remove|stop,
pressureDropPatches, particles, body, meshQuality); a moving body's mesh moves
with the motion solver pfcBodyStretch (constant/dynamicMeshDict).
Monitors: postProcessing/pfc/monitors.csv. Fields: voidfraction, U, p (kinematic), Ksl.
\*---------------------------------------------------------------------------*/

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>

#include "fvCFD.H"
#include "dynamicFvMesh.H"
#include "pimpleControl.H"
#include "constrainHbyA.H"
#include "constrainPressure.H"
#include "fixedFluxPressureFvPatchScalarField.H"
#include "pfcDistributorPressure.H"
#include "seriesFaceInterpolation.H"
#include "fixedValueFvPatchFields.H"
#include "zeroGradientFvPatchFields.H"

#include "bodyCoupling.H"
#include "couplingMonitor.H"
#include "meshQuality.H"
#include "explicitDragLimit.H"
#include "divergenceGuard.H"
#include "extraCorrectors.H"
#include "linearSolveCheck.H"
#include "particleCoupling.H"
#include "pfc/client/participant.hpp"
#include "pfc/core/assert.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace
{

using pfc::protocol::fields::BodyKinematics;
using pfc::protocol::fields::BodyTraction;
using pfc::protocol::fields::ParticleDragImplicit;
using pfc::protocol::fields::ParticleForces;
using pfc::protocol::fields::ParticleRemovals;
using pfc::protocol::fields::ParticleState;

// OpenFOAM programs need its environment (WM_PROJECT_DIR for etc/controlDict);
// set the one found at build time (cmake/FindOpenFOAM.cmake) when the caller
// did not source its bashrc.
void ensureOpenFOAMEnvironment()
{
    if (!std::getenv("WM_PROJECT_DIR"))
    {
        ::setenv("WM_PROJECT_DIR", PFC_OPENFOAM_PROJECT_DIR, 1);
    }
    if (!std::getenv("WM_PROJECT")) ::setenv("WM_PROJECT", "OpenFOAM", 1);
    if (!std::getenv("WM_PROJECT_VERSION")) ::setenv("WM_PROJECT_VERSION", "v1912", 1);
}

// Mean kinematic pressure of a patch, area weighted.
double patchMean(const Foam::volScalarField& p, const Foam::word& patch)
{
    const Foam::label id = p.mesh().boundaryMesh().findPatchID(patch);
    if (id < 0) return 0;
    const auto& magSf = p.mesh().magSf().boundaryField()[id];
    return Foam::gSum(magSf*p.boundaryField()[id])/Foam::gSum(magSf);
}

// The first non-finite value of an array [rows, cols], as "row r column c", or "".
std::string firstNonFinite(const double* a, std::size_t rows, std::size_t cols, const std::vector<double>* tags)
{
    for (std::size_t i = 0; i < rows*cols; ++i)
    {
        if (!std::isfinite(a[i]))
        {
            const std::size_t r = i/cols;
            return fmt::format("row {} (particle tag {:.0f}), column {}: {}", r,
                               tags && r < tags->size() ? (*tags)[r] : -1.0, i % cols, a[i]);
        }
    }
    return {};
}

// Prints a failure, reports it to the coupler when connected, and gives the
// exit code.
int reportFailure(pfc::client::Participant* participant, const std::string& text, int exitCode)
{
    std::fprintf(stderr, "pfcFluidFoam: %s\n", text.c_str());
    try
    {
        if (participant) participant->fail(text);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "pfcFluidFoam: could not report this to the coupler: %s\n", e.what());
    }
    return exitCode;
}

} // namespace


int main(int argc, char *argv[])
{
    ensureOpenFOAMEnvironment();
    argList::addNote
    (
        "Fluid participant of pfc: volume-averaged Navier-Stokes (model A) coupled to a DEM"
    );
    #include "setRootCase.H"
    #include "createTime.H"
    #include "createDynamicFvMesh.H"
    #include "createControl.H"
    #include "createFields.H"

    std::unique_ptr<pfc::client::Participant> participant;
    int exitCode = pfc::exit_code::kSuccess;
    // OpenFOAM's fatal errors become exceptions, so the coupler is told why.
    FatalError.throwExceptions();
    FatalIOError.throwExceptions();
    try
    {
        pfc::fluid::ParticleCoupling coupling(mesh, couplingProperties, rhoFluid.value(), nu.value());
        const Foam::word couplingMode = couplingProperties.getOrDefault<Foam::word>("coupling", "explicit");
        const Foam::word outsidePolicy = couplingProperties.getOrDefault<Foam::word>("outsideParticles", "warn");
        if (couplingMode != "explicit" && couplingMode != "implicit")
            throw pfc::UserError(fmt::format("{}: coupling '{}' is unknown; use explicit or implicit",
                                             couplingProperties.objectPath().c_str(), couplingMode.c_str()));
        if (outsidePolicy != "warn" && outsidePolicy != "ignore" && outsidePolicy != "stop" && outsidePolicy != "remove")
            throw pfc::UserError(fmt::format("{}: outsideParticles '{}' is unknown; use warn, ignore, remove or stop",
                                             couplingProperties.objectPath().c_str(), outsidePolicy.c_str()));
        const bool implicitDrag = couplingMode == "implicit";
        // remove: the fluid tells the DEM which particles left the mesh (field
        // particle_removals, protocols/fields.md); the DEM deletes them.
        const bool removeOutside = outsidePolicy == "remove";
        const Foam::wordList dropPatches =
            couplingProperties.getOrDefault<Foam::wordList>("pressureDropPatches", Foam::wordList());

        pfc::fluid::BodyCoupling body(mesh, couplingProperties, rhoFluid.value());
        body.check_velocity_condition(U);
        // A distributor plate sets the flux through its faces from their pressure
        // (pfcDistributorPressure.H); U there is the plate's mean inflow, which
        // only the momentum equation takes in (docs/fluid-adapter.md says why).
        // The plate (one at most), kept for the run: pEqn.H hands it the fluxes.
        Foam::pfcDistributorPressureFvPatchScalarField* const plate = Foam::distributorPlate(p);
        if (plate)
        {
            plate->checkCoeffs();
            const Foam::fvPatchVectorField& Ub = U.boundaryField()[plate->patch().index()];
            const Foam::fvPatch& patch = plate->patch();
            const double inflow = Foam::gSum(-(patch.Sf() & Ub))/Foam::gSum(patch.magSf());
            if (Ub.type() != Foam::fixedValueFvPatchVectorField::typeName
                || std::abs(inflow - plate->meanVelocity()) > 1e-9*plate->meanVelocity())
            {
                throw pfc::UserError(fmt::format(
                    "{}: patch '{}' ({}) brings in {:g} m/s, but p there is pfcDistributorPressure with "
                    "meanVelocity {:g} m/s; give U the plate's mean inflow there: 'type fixedValue; value uniform "
                    "(...);' with {:g} m/s into the domain, normal to the patch",
                    U.objectPath().c_str(), patch.name().c_str(), Ub.type().c_str(), inflow,
                    plate->meanVelocity(), plate->meanVelocity()));
            }
        }
        // Particles (a DEM) by default; a body case couples none unless it says
        // particles true (the body among particles).
        const bool withParticles = couplingProperties.getOrDefault<bool>("particles", !body.present());
        // The file the PIMPLE keys below come from, for their error messages.
        const std::string fvSolutionFile = (runTime.path()/runTime.system()/"fvSolution").c_str();
        const pfc::fluid::ExtraCorrectors extraCorrectors
        (
            pimple.dict().getOrDefault<label>("nCorrectors", 1),
            pimple.dict().getOrDefault<label>("maxCorrectors", -1),
            pimple.dict().getOrDefault<scalar>("correctorTolerance", -1),
            fvSolutionFile
        );
        if (extraCorrectors.enabled())
        {
            Info<< "pfcFluidFoam: PISO correctors: nCorrectors, then more while a corrector's first pressure "
                << "solve starts above " << extraCorrectors.tolerance() << ", up to " << extraCorrectors.max()
                << " (PIMPLE maxCorrectors, correctorTolerance)" << nl << endl;
        }
        const pfc::fluid::DivergenceGuard divergenceGuard
        (
            pimple.dict().getOrDefault<scalar>
            (
                "maxContinuityError",
                pfc::fluid::DivergenceGuard::kDefaultMaxContinuityError
            ),
            fvSolutionFile
        );
        pfc::fluid::MeshQuality meshQuality(couplingProperties);
        meshQuality.measure(mesh);
        meshQuality.check(0, runTime.value());

        // The face velocity of a moving mesh, for the transient Rhie-Chow term
        // (pEqn.H): face fluxes do not carry over to moved faces, velocities do.
        autoPtr<surfaceVectorField> Uf;
        if (body.moving())
        {
            Uf.reset(new surfaceVectorField
            (
                IOobject("Uf", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::NO_WRITE),
                fvc::interpolate(U)
            ));
            Uf->oldTime();
        }

        std::vector<std::string> offers, needs;
        if (withParticles)
        {
            offers.push_back(ParticleForces::name);
            needs.push_back(ParticleState::name);
        }
        if (withParticles && implicitDrag) offers.push_back(ParticleDragImplicit::name);
        if (withParticles && removeOutside) offers.push_back(ParticleRemovals::name);
        if (body.present()) offers.push_back(BodyTraction::name);
        if (body.moving()) needs.push_back(BodyKinematics::name);
        participant = std::make_unique<pfc::client::Participant>("fluid", offers, needs);
        const auto& welcome = participant->welcome();
        const double dt = welcome.window/welcome.substeps;
        if (std::abs(runTime.deltaTValue() - dt) > 1e-9*dt)
            throw pfc::UserError(fmt::format(
                "{}: deltaT {:.9g} s, but the case file gives this participant dt = {:.9g} s ({} steps per window "
                "of {:.9g} s); set deltaT {:.9g}; in system/controlDict",
                runTime.controlDict().name().c_str(), runTime.deltaTValue(), dt, welcome.substeps,
                welcome.window, dt));
        Info<< "pfcFluidFoam: drag law " << coupling.drag_law_name().c_str()
            << ", void fraction model " << coupling.void_fraction_model_name().c_str()
            << ", " << couplingMode << " drag, " << welcome.substeps << " fluid step(s) per window" << nl << endl;

        pfc::fluid::ExplicitDragLimit dragLimit({participant->name(), couplingProperties.objectPath().c_str(),
                                                  coupling.drag_law_name(), welcome.window, !implicitDrag});
        pfc::fluid::CouplingMonitor monitor((runTime.globalPath()/"postProcessing"/"pfc"/"monitors.csv"));
        std::vector<double> forces, implicitColumns;
        pfc::client::Window w;
        scalar pressureResidual = 0;
        scalar correctorResidual = 0;   // the initial residual of a PISO corrector's first pressure solve
        pfc::fluid::SolutionReport solution;
        // sum over cells of |ddt(eps) + div(phi relative to the mesh)| V / total V, times dt
        // (OpenFOAM's continuityErrs): largest over the window's steps.
        scalar continuityError = 0;
        // A distributor plate's mean inflow is meanVelocity to the pressure
        // solutions' tolerance (pEqn.H): the largest error over the run, and a
        // warning once it passes a tenth of a percent.
        constexpr double kPlateInflowTolerance = 1e-3;
        scalar plateInflowError = 0;
        std::string plateWarning;

        // Where each window's wall time goes (monitors.csv, WindowTimings):
        // steady_clock readings around OpenFOAM, our coupling models and the
        // pfc client calls; a reading costs ~20 ns.
        using Clock = std::chrono::steady_clock;
        const auto secondsSince = [](Clock::time_point t0)
        {
            return std::chrono::duration<double>(Clock::now() - t0).count();
        };
        for (;;)
        {
            pfc::fluid::WindowTimings timings;
            const auto waitStarted = Clock::now();
            if (!participant->next_window(w)) break;
            timings.started = Clock::now();
            timings.seconds_client_wait = std::chrono::duration<double>(timings.started - waitStarted).count();

            pfc::fluid::CouplingReport report;
            auto t0 = Clock::now();
            body.begin_window();
            if (body.moving() && participant->has(BodyKinematics::name))
            {
                const auto kinematics = participant->read(BodyKinematics::name);
                body.set_target(kinematics.f64(), kinematics.count(), w.index);
            }
            // Particles of this window (none before the DEM's first answer).
            if (withParticles && participant->has(ParticleState::name))
            {
                const auto state = participant->read(ParticleState::name);
                const std::size_t n = state.header->rank == 2 ? state.header->shape[0] : 0;
                if (state.header->rank != 2 || state.header->shape[1] != ParticleState::width)
                    throw pfc::UserError(fmt::format("{} of window {} has shape [{}, {}]; expected [N, {}] "
                                                     "(see protocols/fields.md)", ParticleState::name, w.index,
                                                     state.header->shape[0], state.header->shape[1],
                                                     static_cast<std::size_t>(ParticleState::width)));
                const std::string bad = firstNonFinite(state.f64(), n, ParticleState::width, nullptr);
                if (!bad.empty())
                    throw pfc::UserError(fmt::format("participant 'fluid' received a non-finite value in field "
                                                     "{} at sync point {}: {}", ParticleState::name, w.index, bad));
                coupling.set_particles(state.f64(), n);
            }
            timings.seconds_coupling_models += secondsSince(t0);

            const auto fluidStarted = Clock::now();
            continuityError = 0;
            solution = pfc::fluid::SolutionReport();
            for (int s = 0; s < w.substeps; ++s)
            {
                t0 = Clock::now();
                ++runTime;
                timings.seconds_openfoam += secondsSince(t0);
                if (body.present())
                {
                    t0 = Clock::now();
                    // The mesh to this step's pose, checked before the fluid is solved on it.
                    body.move(s, w.substeps, runTime.deltaTValue(), U);
                    if (body.moving())
                    {
                        meshQuality.measure(mesh);
                        meshQuality.check(w.index, runTime.value());
                    }
                    timings.seconds_body += secondsSince(t0);
                }
                t0 = Clock::now();
                if (s == 0)
                {
                    coupling.update_void_fraction(voidfraction, report);
                    voidfractionf = fvc::interpolate(voidfraction);
                }
                coupling.update_drag(U, voidfraction, Ksl, KslUp);
                timings.seconds_coupling_models += secondsSince(t0);

                t0 = Clock::now();
                while (pimple.loop())
                {
                    #include "UEqn.H"
                    int correctors = 0;
                    while (pimple.correct())
                    {
                        #include "pEqn.H"
                        ++correctors;
                    }
                    // Beyond nCorrectors while the step is not converged (extraCorrectors.H).
                    while (extraCorrectors.another(correctors, correctorResidual))
                    {
                        #include "pEqn.H"
                        ++correctors;
                    }
                    solution.correctors = std::max(solution.correctors, correctors);
                }
                if (plate) plateInflowError = max(plateInflowError, plate->meanInflowError());
                solution.corrector_residual = max(solution.corrector_residual, correctorResidual);
                {
                    // OpenFOAM's CourantNo.H with the interstitial flux relative to the mesh.
                    const scalarField sumPhi(fvc::surfaceSum(mag(phi/voidfractionf))().primitiveField());
                    solution.max_courant = max
                    (
                        solution.max_courant,
                        0.5*gMax(sumPhi/mesh.V().field())*runTime.deltaTValue()
                    );
                }
                {
                    // phi is relative to the mesh motion here (pEqn.H).
                    const volScalarField contErr(fvc::ddt(voidfraction) + fvc::div(phi));
                    const scalar stepError =
                        runTime.deltaTValue()*gSum(mag(contErr.primitiveField())*mesh.V().field())/gSum(mesh.V().field());
                    continuityError = max(continuityError, stepError);
                    // Before the step's fields are written (divergenceGuard.H).
                    divergenceGuard.check(stepError, solution.max_courant, w.index, runTime.value());
                }
                runTime.write();
                timings.seconds_openfoam += secondsSince(t0);
                t0 = Clock::now();
                participant->heartbeat();
                timings.seconds_client_send += secondsSince(t0);
            }
            const double secondsFluid = secondsSince(fluidStarted);

            t0 = Clock::now();
            if (report.outside > 0)
            {
                const std::string text = fmt::format("{} of {} particles lie outside the fluid mesh at sync point {} "
                                                     "(t = {:.6g} s); they get no fluid force",
                                                     report.outside, report.particles, w.index, w.time);
                if (outsidePolicy == "stop")
                    throw pfc::UserError(text + " (outsideParticles stop in constant/couplingProperties)");
                if (outsidePolicy == "warn") Warning<< text.c_str() << endl;
                if (removeOutside) Info<< "pfcFluidFoam: " << text.c_str() << "; the DEM removes them" << endl;
            }

            const auto& ps = coupling.particles();
            coupling.compute_forces(U, gradp, Ksl, KslUp, forces, implicitDrag ? &implicitColumns : nullptr, report);
            const std::string bad = firstNonFinite(forces.data(), ps.size(), ParticleForces::width, &ps.tag);
            if (!bad.empty())
                throw pfc::UserError(fmt::format("participant 'fluid' computed a non-finite value in field "
                                                 "{} at sync point {}: {}", ParticleForces::name, w.index, bad));
            // Explicit drag beyond its stability limit stops here, before these forces are sent.
            const std::string dragWarning = dragLimit.check(ps, coupling.ksl(), w.index, w.time);
            if (!dragWarning.empty()) Warning<< dragWarning.c_str() << endl;
            if (plate && plateWarning.empty() && plateInflowError > kPlateInflowTolerance)
            {
                plateWarning = fmt::format(
                    "the distributor plate's mean inflow missed meanVelocity by {:.3g}% by sync point {} (t = {:.9g} "
                    "s): its plenum pressure is solved with p and is as exact as p's solutions; tighten p's "
                    "tolerance in {}", 100*plateInflowError, w.index, w.time,
                    fvSolutionFile);
                Warning<< "participant '" << participant->name().c_str() << "': " << plateWarning.c_str() << endl;
            }
            pfc::protocol::EndReport endReport;
            dragLimit.add_to(endReport);
            if (plate)
            {
                endReport.counters.emplace_back("largest mean-inflow error of the distributor plate (relative)",
                                                plateInflowError);
                if (!plateWarning.empty()) endReport.notes.push_back(plateWarning);
            }
            participant->set_end_report(std::move(endReport));
            double drop = 0;
            if (dropPatches.size() == 2)
                drop = rhoFluid.value()*(patchMean(p, dropPatches[0]) - patchMean(p, dropPatches[1]));
            timings.seconds_coupling_models += secondsSince(t0);

            if (body.present())
            {
                t0 = Clock::now();
                body.compute_traction(w.index, runTime.value());
                timings.seconds_body += secondsSince(t0);
            }

            t0 = Clock::now();
            if (body.present())
            {
                const std::vector<double> traction = body.traction_row();
                participant->write(BodyTraction::name, pfc::protocol::ElementType::f64, {BodyTraction::width},
                                   traction.data());
            }
            if (withParticles)
                participant->write(ParticleForces::name, pfc::protocol::ElementType::f64,
                                   {ps.size(), ParticleForces::width}, forces.data());
            if (withParticles && implicitDrag)
                participant->write(ParticleDragImplicit::name, pfc::protocol::ElementType::f64,
                                   {ps.size(), ParticleDragImplicit::width}, implicitColumns.data());
            if (withParticles && removeOutside)
            {
                const std::vector<double> gone = coupling.outside_tags();
                participant->write(ParticleRemovals::name, pfc::protocol::ElementType::f64, {gone.size()},
                                   gone.data());
            }
            participant->finish_window();
            timings.finished = Clock::now();
            timings.seconds_client_send += std::chrono::duration<double>(timings.finished - t0).count();
            // After the ack, so that writing the monitors overlaps the next participant's work.
            monitor.write(runTime.value(), w.index, report, drop, pressureResidual, secondsFluid, timings,
                          continuityError, meshQuality.report(), body.report(), solution);
        }
        runTime.writeNow();
        Info<< "End\n" << endl;
    }
    // OpenFOAM's fatal errors come from the case's dictionaries, mesh and
    // fields: user errors (pfc/core/exit_codes.hpp).
    catch (const Foam::error& e)
    {
        exitCode = reportFailure
        (
            participant.get(),
            fmt::format("OpenFOAM stopped: {}", e.message().c_str()),
            pfc::exit_code::kUserError
        );
    }
    catch (const pfc::client::RunStopped& e)
    {
        // The coupler ended the run and says why in its own output.
        std::fprintf(stderr, "pfcFluidFoam: %s\n", e.what());
        exitCode = pfc::exit_code::kRunStopped;
    }
    catch (const pfc::UserError& e)
    {
        exitCode = reportFailure(participant.get(), e.what(), pfc::exit_code::kUserError);
    }
    catch (const std::exception& e)
    {
        // A bug, or a malformed message (pfc::client::MalformedMessage, which
        // the client library has reported already: fail() sends once).
        exitCode = reportFailure
        (
            participant.get(),
            fmt::format("internal error (a bug of pfcFluidFoam; please report it): {}", e.what()),
            pfc::exit_code::kInternalError
        );
    }
    // A return from main would destroy argList, whose parallel-run control
    // ends the process with UPstream::exit(0) whatever main returned: end it
    // here with this run's code, once the connection is closed (so that the
    // last message to the coupler leaves).
    participant.reset();
    Foam::UPstream::exit(exitCode);
    return exitCode;
}
