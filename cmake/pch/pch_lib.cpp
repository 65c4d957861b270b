// The precompiled headers' donor for libraries (cmake/EeballPch.cmake).
