// HDF5 property lists for parallel access (MPI-IO driver, collective transfers).
// Kept in the parallel module because they need the MPI communicator.
#pragma once

#include <hdf5.h>

namespace spinflex {

hid_t parallel_file_access(); // H5P file-access list on the MPI-IO driver (caller closes)
hid_t collective_transfer();  // H5P transfer list with collective MPI-IO (caller closes)

} // namespace spinflex
