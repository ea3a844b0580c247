// Fuzz target: rigs.bin (stratview::colmap::ParseRigsBinary).
#include "fuzz_binary_readers.h"
STRATVIEW_FUZZ_BINARY(ParseRigsBinary)
