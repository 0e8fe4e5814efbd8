//! `fmuResourceLocation` to a path. It is a URI (`file:///a%20b/resources`, also the
//! one-slash form `file:/a/resources`), percent-encoded; some importers pass a plain path.

use std::path::PathBuf;

/// The local folder named by the location, or why there is none.
pub fn resources_path(location: &str) -> Result<PathBuf, String> {
    match url::Url::parse(location) {
        Ok(url) if url.scheme() == "file" => url
            .to_file_path()
            .map_err(|()| format!("fmuResourceLocation \"{location}\" is not a local file URI")),
        Ok(url) => Err(format!(
            "fmuResourceLocation \"{location}\" has scheme \"{}\", not file",
            url.scheme()
        )),
        Err(url::ParseError::RelativeUrlWithoutBase) if location.starts_with('/') => {
            Ok(PathBuf::from(location))
        }
        Err(e) => Err(format!(
            "fmuResourceLocation \"{location}\" is not a URI: {e}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::resources_path;
    use std::path::PathBuf;

    #[test]
    fn decodes_file_uris() {
        assert_eq!(
            resources_path("file:///a%20b/resources").unwrap(),
            PathBuf::from("/a b/resources")
        );
        assert_eq!(
            resources_path("file:/a/resources").unwrap(),
            PathBuf::from("/a/resources")
        );
        assert_eq!(
            resources_path("file:///tmp/x/resources/").unwrap(),
            PathBuf::from("/tmp/x/resources/")
        );
        assert_eq!(
            resources_path("file://localhost/srv/r").unwrap(),
            PathBuf::from("/srv/r")
        );
        assert_eq!(
            resources_path("/plain/path").unwrap(),
            PathBuf::from("/plain/path")
        );
    }

    #[test]
    fn rejects_other_locations() {
        assert!(
            resources_path("http://example.org/r")
                .unwrap_err()
                .contains("scheme \"http\"")
        );
        assert!(resources_path("relative/dir").is_err());
    }
}
