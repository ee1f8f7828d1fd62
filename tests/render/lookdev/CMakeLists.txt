# Parsing, keys, font and sheet (no rendering).
bubbles_test(test_render_lookdev LABELS render
  SOURCES test_lookdev_vary.cpp test_bitmap_font.cpp test_contact_sheet.cpp
  DEPS bubbles_render_lookdev)
# run_lookdev end to end on a 32x24, 2 spp frame (well under a second).
bubbles_test(test_render_lookdev_run LABELS render SOURCES test_run_lookdev.cpp DEPS bubbles_render_lookdev)
