# Renders a replay page (viz/replay_page.hpp) in headless Chromium and checks the picture:
#   cmake -DCHROMIUM=... -DPYTHON=... -DPAGE=<page.html> -DWORK=<scratch dir> -DCHECK=<check_replay_png.py> -P replay_render.cmake
# 1. The page, opened from disk, reaches <body data-state="ready"> (three.js loaded from the page
#    itself, WebGL up, the first frame drawn) and not "error".
# 2. Screenshots at 5% and 60% of the run: the 3D view is not blank in either, and the robot moved
#    between them (check_replay_png.py).
# Exits 77 (skipped, saying why) when Chromium is not installed; scripts/install-deps.sh installs it.
if(NOT CHROMIUM)
  message("SKIP: Debian's chromium is not installed (scripts/install-deps.sh installs it)")
  cmake_language(EXIT 77)
endif()
if(NOT EXISTS "${PAGE}")
  message(FATAL_ERROR "no replay page at ${PAGE}: the demo that writes it did not (see its output: three.js missing?)")
endif()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(flags --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
          --disable-component-update --disable-sync --disable-dev-shm-usage --enable-unsafe-swiftshader --use-angle=swiftshader
          --hide-scrollbars --window-size=1400,900 --virtual-time-budget=8000)

execute_process(COMMAND "${CHROMIUM}" ${flags} --user-data-dir=${WORK}/profile-dom --dump-dom "file://${PAGE}#f=0.05"
                OUTPUT_VARIABLE dom ERROR_VARIABLE log RESULT_VARIABLE rc TIMEOUT 120)
string(REGEX MATCH "<body[^>]*data-state=\"[a-z]*\"" body "${dom}")
message("chromium --dump-dom: exit ${rc}, ${body}")
if(NOT body MATCHES "data-state=\"ready\"")
  string(REGEX MATCH "<div id=\"view\"[^>]*>[^<]*" view "${dom}")
  message(FATAL_ERROR "the replay page did not get ready: ${body} ${view}\n${log}")
endif()

set(shots)
foreach(at 0.05 0.6)
  set(shot ${WORK}/replay-${at}.png)
  execute_process(COMMAND "${CHROMIUM}" ${flags} --user-data-dir=${WORK}/profile-${at} --screenshot=${shot} "file://${PAGE}#f=${at}"
                  OUTPUT_QUIET ERROR_VARIABLE log RESULT_VARIABLE rc TIMEOUT 120)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${shot})
    message(FATAL_ERROR "chromium took no screenshot at f=${at} (exit ${rc}):\n${log}")
  endif()
  list(APPEND shots ${shot})
endforeach()
execute_process(COMMAND "${PYTHON}" "${CHECK}" ${shots} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the replay page's pictures failed the check (screenshots kept in ${WORK})")
endif()
