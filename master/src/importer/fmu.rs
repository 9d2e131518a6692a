//! An opened FMU: the unpacked archive, its model description and its loaded binary.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use tempfile::TempDir;

use super::archive;
use super::error::ImportError;
use super::instance::Instance;
use super::library::Library;
use super::model_description::{ModelDescription, ValueReference, Variable};

/// The platform folder and library suffix of FMI 2.0 binaries for the running target.
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
const PLATFORM: Option<(&str, &str)> = Some(("linux64", "so"));
#[cfg(all(target_os = "linux", target_pointer_width = "32"))]
const PLATFORM: Option<(&str, &str)> = Some(("linux32", "so"));
#[cfg(all(target_os = "macos", target_pointer_width = "64"))]
const PLATFORM: Option<(&str, &str)> = Some(("darwin64", "dylib"));
#[cfg(not(any(
    target_os = "linux",
    all(target_os = "macos", target_pointer_width = "64")
)))]
const PLATFORM: Option<(&str, &str)> = None;

/// What an `Fmu` and all its instances share. Field order is drop order: the library is closed
/// before the unpacked folder is removed.
pub(crate) struct Shared {
    pub library: Library,
    pub model_description: ModelDescription,
    pub label: String,
    pub resource_location: String,
    pub live_instances: AtomicUsize,
    pub folder: TempDir,
}

/// An FMI 2.0 Co-Simulation FMU, unpacked into a temporary folder that is removed when the `Fmu`
/// and every `Instance` made from it are dropped.
///
/// `Fmu` is `Send + Sync`. Instances of one `Fmu` share one loaded copy of the binary (and its
/// global data); campaign workers that run in parallel should each `Fmu::open` their own copy,
/// since FMI 2.0 does not promise that different instances may be called from different threads
/// at once.
pub struct Fmu {
    shared: Arc<Shared>,
    path: PathBuf,
}

impl Fmu {
    /// Unpacks the `.fmu` at `path`, parses and checks its modelDescription.xml (FMI 2.0,
    /// Co-Simulation) and loads `binaries/<platform>/<modelIdentifier>.so`.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, ImportError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let folder = archive::unpack(path, &label)?;
        let description_path = folder.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&description_path).map_err(|source| ImportError::Io {
            fmu: label.clone(),
            context: "cannot read modelDescription.xml from the archive".to_owned(),
            source,
        })?;
        let model_description = ModelDescription::parse(&xml, &label)?;
        let (platform, suffix) = PLATFORM.ok_or_else(|| ImportError::Unsupported {
            fmu: label.clone(),
            reason: "the importer supports Linux and macOS binaries only".to_owned(),
        })?;
        let binary = folder
            .path()
            .join("binaries")
            .join(platform)
            .join(format!("{}.{suffix}", model_description.model_identifier()));
        if !binary.is_file() {
            return Err(ImportError::MissingBinary {
                fmu: label,
                path: binary,
            });
        }
        let library = Library::load(&binary, &label)?;
        let resource_location = file_uri(&folder.path().join("resources"));
        Ok(Fmu {
            shared: Arc::new(Shared {
                library,
                model_description,
                label,
                resource_location,
                live_instances: AtomicUsize::new(0),
                folder,
            }),
            path: path.to_owned(),
        })
    }

    /// The `.fmu` file this was opened from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The folder the archive was unpacked into (exists while the Fmu or an instance lives).
    pub fn unpacked_folder(&self) -> &Path {
        self.shared.folder.path()
    }

    /// The `fmuResourceLocation` URI given to fmi2Instantiate (file URI of `resources/`).
    pub fn resource_location(&self) -> &str {
        &self.shared.resource_location
    }

    /// The parsed and checked `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription {
        &self.shared.model_description
    }

    /// The variable called `name` (error names the variable and the FMU).
    pub fn variable(&self, name: &str) -> Result<&Variable, ImportError> {
        self.shared.model_description.variable(name)
    }

    /// Value reference of the Real variable `name`.
    pub fn real_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared.model_description.real_ref(name)
    }

    /// Value reference of the Integer variable `name`.
    pub fn integer_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared.model_description.integer_ref(name)
    }

    /// Value reference of the Boolean variable `name`.
    pub fn boolean_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared.model_description.boolean_ref(name)
    }

    /// Value reference of the String variable `name`.
    pub fn string_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared.model_description.string_ref(name)
    }

    /// Creates a Co-Simulation instance (fmi2Instantiate, visible = false). `logging_on` asks the
    /// FMU to log (its messages go to the `log` target `srths::fmu`).
    pub fn instantiate(
        &self,
        instance_name: &str,
        logging_on: bool,
    ) -> Result<Instance, ImportError> {
        let only_once = self
            .shared
            .model_description
            .co_simulation
            .can_be_instantiated_only_once_per_process;
        let previous = self.shared.live_instances.fetch_add(1, Ordering::AcqRel);
        if only_once && previous > 0 {
            self.shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(ImportError::Unsupported {
                fmu: self.shared.label.clone(),
                reason: format!(
                    "cannot instantiate \"{instance_name}\": canBeInstantiatedOnlyOncePerProcess \
                     is true and an instance exists"
                ),
            });
        }
        Instance::new(Arc::clone(&self.shared), instance_name, logging_on).inspect_err(|_| {
            self.shared.live_instances.fetch_sub(1, Ordering::AcqRel);
        })
    }
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field(
                "model_identifier",
                &self.model_description().model_identifier(),
            )
            .finish()
    }
}

/// `file://` URI of an absolute path, percent-encoding all but RFC 3986 unreserved characters
/// and `/`.
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &byte in path.as_os_str().as_encoded_bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~/".contains(&byte) {
            uri.push(byte as char);
        } else {
            uri.push_str(&format!("%{byte:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::file_uri;
    use std::path::Path;

    #[test]
    fn file_uris_are_absolute_and_percent_encoded() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résumé/resources")),
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9/resources"
        );
    }
}
