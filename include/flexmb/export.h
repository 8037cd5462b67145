/*
 * FMB_API marks a declaration of flexmb's public API. The libraries are compiled with hidden
 * visibility (-fvisibility=hidden): what FMB_API does not mark stays inside them, so that the
 * dynamic symbols of libflexmb.so and libflexmb_fe.so are exactly the declarations of these
 * headers. The build of a shared library defines FLEXMB_BUILDING_SHARED; a user never does.
 */
#ifndef FLEXMB_EXPORT_H
#define FLEXMB_EXPORT_H

#if defined(FLEXMB_BUILDING_SHARED) && (defined(__GNUC__) || defined(__clang__))
#define FMB_API __attribute__((visibility("default")))
#else
#define FMB_API
#endif

#endif /* FLEXMB_EXPORT_H */
