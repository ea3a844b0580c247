// Fuzz target: images.bin (stratview::colmap::ParseImagesBinary).
#include "fuzz_binary_readers.h"
STRATVIEW_FUZZ_BINARY(ParseImagesBinary)
