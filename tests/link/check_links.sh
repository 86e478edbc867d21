#!/usr/bin/env bash
# The targets along the arrows, checked on the built artefacts:
#   check_links.sh ENGINE_ARCHIVE PROGRAM...
# the GL engine's archive references no glfw* symbol and no eglCreateContext (it makes no window
# and no context), and each PROGRAM (linking only the animation runtime, the cascade math or the
# software rasterizer) runs and has no libGL, libEGL, libGLX, libepoxy, libglfw or
# libOpenImageIO in its ldd.
set -euo pipefail
engine=$1
shift
status=0
undefined=$(nm -C --undefined-only "$engine" | awk '{print $NF}' | sort -u)
if grep -E '^(glfw|eglCreateContext$)' <<<"$undefined"; then
  echo "check_links: $engine references the symbols above"
  status=1
fi
for program in "$@"; do
  if ldd "$program" | grep -E 'lib(GL|EGL|GLX|OpenGL|epoxy|glfw|OpenImageIO)'; then
    echo "check_links: $(basename "$program") links the libraries above"
    status=1
  fi
  "$program" >/dev/null || { echo "check_links: $(basename "$program") failed"; status=1; }
done
[ "$status" = 0 ] && echo "check_links: engine archive and $# GL-free programs clean"
exit "$status"
