# engine: GL, scene and views come with the engine issue. For now it holds the app: the command
# line (a library the tests link) and the thin main.
add_subdirectory(app)
