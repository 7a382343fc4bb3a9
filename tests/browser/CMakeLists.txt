# The front explorer in headless Chromium (tests/browser/test_explorer.py). Its screenshots go
# to <build>/explorer-screenshots; scripts/explorer-screenshots.sh copies them into docs/.
add_test(NAME browser_explorer
         COMMAND ${MOFB_PYTHON_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/test_explorer.py)
set_tests_properties(browser_explorer PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MOFB_CLI=$<TARGET_FILE:mofb_cli>;MOFB_SCREENSHOT_DIR=${PROJECT_BINARY_DIR}/explorer-screenshots;PYTHONDONTWRITEBYTECODE=1"
  # The module skips, naming what is missing, only where no browser can be installed.
  SKIP_REGULAR_EXPRESSION "(is|are) not installed"
  TIMEOUT 900)
