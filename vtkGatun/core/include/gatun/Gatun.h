// Gatun core: the whole public API.
#pragma once
#include "gatun/Decoder.h"
#include "gatun/Encoder.h"
#include "gatun/Mesh.h"
#include "gatun/PieceRender.h"
#include "gatun/Pieces.h"
#include "gatun/Stats.h"
#include "gatun/Status.h"
#include "gatun/TetStream.h"
