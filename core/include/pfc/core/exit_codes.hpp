#pragma once
// The exit codes of every pfc program (pfc, pfcFluidFoam, pfc-liggghts,
// pfc-dummy, pfc-replay, pfc-stokes-fluid), one convention for all; what each
// means for the user: docs/architecture.md, "Exit codes". A script or test
// may rely on them.
namespace pfc::exit_code {

// The program did its whole job (for a participant: every window and the
// coupler's bye; for pfc run: every participant too).
inline constexpr int kSuccess = 0;

// The coupled run was stopped because of another program: for a participant,
// the coupler ended the run (another participant failed or went silent, and
// the coupler's output names it); for pfc run, a participant failed, hung or
// exited early (pfc's message names it).
inline constexpr int kRunStopped = 1;

// A user error: a bad case file, input script, dictionary or command line. The
// program's one message names the file or key and the fix.
inline constexpr int kUserError = 2;

// An internal error: a bug of pfc or a library failing underneath, including a
// malformed message on the wire. The message says so; report it with the logs.
inline constexpr int kInternalError = 3;

// pfc run: the run went to its end, but a participant reported warnings in its
// end report (e.g. particles LIGGGHTS lost, with pfc-liggghts --lost-particles
// warn): not a plain success. The summary lists them.
inline constexpr int kFinishedWithWarnings = 4;

// For a command line that did not parse (CLI11's CLI::ParseError): prints the
// message (or the --help text) as CLI11 does; an error is a user error, help
// is success. A template, so that this header needs no CLI11.
//   try { app.parse(argc, argv); }
//   catch (const CLI::ParseError& e) { return pfc::exit_code::of_command_line(app, e); }
template <class App, class ParseError>
int of_command_line(App& app, const ParseError& error) {
  return app.exit(error) == 0 ? kSuccess : kUserError;
}

}  // namespace pfc::exit_code
