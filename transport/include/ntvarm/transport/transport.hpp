#pragma once

// Everything of the DDS layer in one include.
#include "ntvarm/msg/idl_text.hpp"
#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/bounded_string.hpp"
#include "ntvarm/transport/cdr.hpp"
#include "ntvarm/transport/error.hpp"
#include "ntvarm/transport/loopback_config.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/qos.hpp"
#include "ntvarm/transport/reader.hpp"
#include "ntvarm/transport/sample.hpp"
#include "ntvarm/transport/sequence.hpp"
#include "ntvarm/transport/topic.hpp"
#include "ntvarm/transport/waitset.hpp"
#include "ntvarm/transport/writer.hpp"
