// Fuzz target: cameras.bin (stratview::colmap::ParseCamerasBinary).
#include "fuzz_binary_readers.h"
STRATVIEW_FUZZ_BINARY(ParseCamerasBinary)
