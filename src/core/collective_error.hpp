// An error that every rank raises together (after a broadcast of the message), so the
// job can end cleanly with one message from rank 0 instead of an abort.
#pragma once

#include "core/error.hpp"

namespace spinflex {

class CollectiveError : public Error {
  public:
    using Error::Error;
};

} // namespace spinflex
