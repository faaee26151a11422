// synil_curate's HDF5 outputs (docs/curation.md): a robomimic filter key naming the kept demos,
// and a D4RL file holding only the kept episodes' rows. Every libhdf5 call on a file synil did not
// just write runs in a forked child (isolated_read.h), as the readers' do.
#pragma once

#include <string>
#include <vector>

namespace synil {

// The demo groups of a robomimic file in the order readRobomimicHdf5 reads them (demo_2 before
// demo_10), only those in mask/<filterKey> when it is given: episode i of the loaded dataset is
// demo i of this list.
std::vector<std::string> robomimicDemoNames(const std::string& path, const std::string& filterKey);

// Adds mask/<key> to a robomimic file (opened for writing): fixed-length byte strings naming
// `demos` (robomimic's convention, h5py reads b"demo_3"). InputError naming the file if mask/<key>
// exists already or a demo is not a group of data/.
void addRobomimicFilterKey(const std::string& path, const std::string& key,
                           const std::vector<std::string>& demos);

struct RowSpan {
  long first = 0, count = 0;
};

// A copy of the D4RL file `input` with only the rows in `spans` (in the given order) of every
// dataset whose first dimension is the row count of `observations` (the per-step datasets,
// infos/* included), their bytes and types unchanged; every other dataset, group and attribute
// is copied as it is. Written to OUTPUT.partial and renamed on success. InputError naming the
// file and dataset for a span outside the rows or a per-step dataset of variable-length values.
void writeD4rlRows(const std::string& input, const std::string& output,
                   const std::vector<RowSpan>& spans);

}  // namespace synil
