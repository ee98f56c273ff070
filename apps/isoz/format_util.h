// The command line's number formatting: isoz/report/number_text.h, whose
// functions the commands (namespace isoz::cli) call unqualified.
#pragma once

#include "isoz/report/number_text.h"

namespace isoz::cli {

using report::bytesText;
using report::fixed;
using report::secondsText;
using report::withCommas;

}  // namespace isoz::cli
