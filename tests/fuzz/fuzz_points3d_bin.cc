// Fuzz target: points3d.bin (stratview::colmap::ParsePoints3DBinary).
#include "fuzz_binary_readers.h"
STRATVIEW_FUZZ_BINARY(ParsePoints3DBinary)
