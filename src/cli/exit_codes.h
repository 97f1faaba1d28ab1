#pragma once
// The exit codes of every shoal command (README, `shoal --help`).
//   0  the command did what it was asked and its result is positive: the
//      mission reached its goal with every safety bound held, the check passed;
//   1  internal error (a bug: please report it);
//   2  bad input: one message naming the file, line or key and the problem,
//      nothing written;
//   3  the command ran and its result is negative: the mission failed (outcome
//      other than its goal, or a safety bound broken), a certificate does not
//      hold, a verification found an exceedance. Every result is still written
//      and stderr has a one-line reason.
namespace shoal::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailed = 3;

// The text of `shoal --help`'s footer and of the README's table.
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 success (goal reached, every bound held, check passed); 3 the result is negative "
    "(mission failed, bound broken, not certified; results are still written, stderr says why); "
    "2 bad input (nothing written); 1 internal error.";

}  // namespace shoal::cli
