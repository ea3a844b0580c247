// Fuzz target: frames.bin (stratview::colmap::ParseFramesBinary).
#include "fuzz_binary_readers.h"
STRATVIEW_FUZZ_BINARY(ParseFramesBinary)
