// The GL 4.5 core API as loaded by glad (generated at build time), for dvr_gl's own sources.
// glad must come before <GL/osmesa.h>, which otherwise includes the system <GL/gl.h>.
#pragma once

#include <glad/gl.h>
