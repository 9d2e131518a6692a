//! An opened FMU: the unpacked archive, its model description and its loaded binary.

use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use tempfile::TempDir;

use super::archive::{self, ArchiveLimits, MODEL_DESCRIPTION};
use super::error::ImportError;
use super::instance::Instance;
use super::library::Library;
use srths_fmi_schema::fmi2::{ModelDescription, ValueReference, Variable};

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

/// An FMU archive unpacked (once) into a temporary folder, its model description parsed and
/// checked; [`UnpackedFmu::load`] loads its binary, as many times as there are parallel users.
/// The folder is removed when the `UnpackedFmu` and everything loaded from it are dropped.
pub struct UnpackedFmu {
    path: PathBuf,
    label: String,
    model_description: ModelDescription,
    /// `binaries/<platform>/<modelIdentifier>.<suffix>` in the folder.
    binary: PathBuf,
    resource_location: String,
    /// Per load slot: whether a loaded `Fmu` uses it. Slot 0 is the unpacked binary, slot n > 0
    /// a copy of it made by [`Slot::acquire`] (dlopen gives one file one copy of its code and
    /// global data, so parallel users each need their own file).
    slots: Mutex<Vec<bool>>,
    folder: TempDir,
}

impl UnpackedFmu {
    /// Unpacks the `.fmu` at `path` with the default caps ([`ArchiveLimits::DEFAULT`]), parses
    /// and checks its modelDescription.xml (FMI 2.0, Co-Simulation) and checks that the binary
    /// for this platform is there.
    pub fn unpack(path: impl AsRef<Path>) -> Result<Arc<UnpackedFmu>, ImportError> {
        UnpackedFmu::unpack_with_limits(path, &ArchiveLimits::DEFAULT)
    }

    /// [`UnpackedFmu::unpack`] with other caps.
    pub fn unpack_with_limits(
        path: impl AsRef<Path>,
        limits: &ArchiveLimits,
    ) -> Result<Arc<UnpackedFmu>, ImportError> {
        let path = path.as_ref();
        let label = path.display().to_string();
        let folder = archive::unpack(path, &label, limits)?;
        let read_error = |source| ImportError::Io {
            fmu: label.clone(),
            context: format!("cannot read {MODEL_DESCRIPTION} from the archive"),
            source,
        };
        let mut xml = String::new();
        archive::open_regular(&folder.path().join(MODEL_DESCRIPTION))
            .map_err(read_error)?
            .take(limits.max_model_description_bytes)
            .read_to_string(&mut xml)
            .map_err(read_error)?;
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
        if std::fs::symlink_metadata(&binary).is_err() {
            return Err(ImportError::MissingBinary {
                fmu: label,
                path: binary,
            });
        }
        let resource_location = file_uri(&folder.path().join("resources"));
        Ok(Arc::new(UnpackedFmu {
            path: path.to_owned(),
            label,
            model_description,
            binary,
            resource_location,
            slots: Mutex::new(Vec::new()),
            folder,
        }))
    }

    /// Loads the binary (a copy of it while another `Fmu` of this archive is loaded), resolves
    /// the FMI functions and checks the types platform and the FMI version.
    pub fn load(self: &Arc<Self>) -> Result<Fmu, ImportError> {
        let slot = Slot::acquire(self)?;
        let library = Library::load(&slot.binary(), &self.label)?;
        Ok(Fmu {
            shared: Arc::new(Shared {
                library,
                live_instances: AtomicUsize::new(0),
                slot,
            }),
        })
    }

    /// The `.fmu` file this was unpacked from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The folder the archive was unpacked into.
    pub fn folder(&self) -> &Path {
        self.folder.path()
    }

    /// The parsed and checked `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription {
        &self.model_description
    }
}

/// One load slot of an [`UnpackedFmu`], held by an `Fmu` until its library is closed.
pub(crate) struct Slot {
    unpacked: Arc<UnpackedFmu>,
    index: usize,
}

impl Slot {
    /// Takes the first free slot, copying the binary for it if the slot is new.
    fn acquire(unpacked: &Arc<UnpackedFmu>) -> Result<Slot, ImportError> {
        let mut slots = unpacked
            .slots
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let index = match slots.iter().position(|used| !used) {
            Some(free) => free,
            None => {
                let index = slots.len();
                if index > 0 {
                    copy_binary(unpacked, &slot_binary(&unpacked.binary, index))?;
                }
                slots.push(false);
                index
            }
        };
        slots[index] = true;
        Ok(Slot {
            unpacked: Arc::clone(unpacked),
            index,
        })
    }

    /// The binary file of this slot.
    fn binary(&self) -> PathBuf {
        slot_binary(&self.unpacked.binary, self.index)
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        let mut slots = self
            .unpacked
            .slots
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        slots[self.index] = false;
    }
}

/// The binary of slot `index`: the unpacked one for 0, `<name>.srths-copy<index>.<suffix>`
/// beside it (same folder, so that an FMU finding its files relative to its binary still does).
fn slot_binary(binary: &Path, index: usize) -> PathBuf {
    if index == 0 {
        return binary.to_owned();
    }
    let stem = binary.file_stem().unwrap_or_default().to_string_lossy();
    let suffix = binary.extension().unwrap_or_default().to_string_lossy();
    binary.with_file_name(format!("{stem}.srths-copy{index}.{suffix}"))
}

/// Copies the unpacked binary to `target` (a new file: an archive entry of that name is refused
/// rather than loaded).
fn copy_binary(unpacked: &UnpackedFmu, target: &Path) -> Result<(), ImportError> {
    let io_error = |context: String| {
        move |source| ImportError::Io {
            fmu: unpacked.label.clone(),
            context,
            source,
        }
    };
    let mut source = archive::open_regular(&unpacked.binary).map_err(io_error(format!(
        "cannot open {}",
        unpacked.binary.display()
    )))?;
    let mut copy = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .mode(0o755)
        .custom_flags(libc::O_NOFOLLOW | libc::O_CLOEXEC)
        .open(target)
        .map_err(io_error(format!("cannot create {}", target.display())))?;
    std::io::copy(&mut source, &mut copy)
        .map_err(io_error(format!("cannot write {}", target.display())))?;
    Ok(())
}

/// What an `Fmu` and all its instances share. Field order is drop order: the library is closed
/// before its slot is freed, and the folder (held by the slot) is removed last.
pub(crate) struct Shared {
    pub library: Library,
    pub live_instances: AtomicUsize,
    slot: Slot,
}

impl Shared {
    /// The parsed and checked `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription {
        &self.slot.unpacked.model_description
    }

    /// The FMU's name in errors (its file).
    pub fn label(&self) -> &str {
        &self.slot.unpacked.label
    }

    /// The `fmuResourceLocation` URI given to fmi2Instantiate.
    pub fn resource_location(&self) -> &str {
        &self.slot.unpacked.resource_location
    }
}

/// An FMI 2.0 Co-Simulation FMU: an unpacked archive ([`UnpackedFmu`]) and one loaded copy of its
/// binary. The folder is removed when the `Fmu`, every `Instance` made from it and its
/// `UnpackedFmu` are dropped.
///
/// `Fmu` is `Send + Sync`. Instances of one `Fmu` share one loaded copy of the binary (and its
/// global data); campaign workers that run in parallel should each load their own `Fmu` from one
/// shared [`UnpackedFmu`] (the archive is then unpacked once), since FMI 2.0 does not promise
/// that different instances may be called from different threads at once.
pub struct Fmu {
    shared: Arc<Shared>,
}

impl Fmu {
    /// Unpacks the `.fmu` at `path` ([`UnpackedFmu::unpack`], the default caps) and loads
    /// `binaries/<platform>/<modelIdentifier>.so` ([`UnpackedFmu::load`]).
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, ImportError> {
        UnpackedFmu::unpack(path)?.load()
    }

    /// The `.fmu` file this was opened from.
    pub fn path(&self) -> &Path {
        &self.shared.slot.unpacked.path
    }

    /// The folder the archive was unpacked into (exists while the Fmu or an instance lives).
    pub fn unpacked_folder(&self) -> &Path {
        self.shared.slot.unpacked.folder()
    }

    /// The `fmuResourceLocation` URI given to fmi2Instantiate (file URI of `resources/`).
    pub fn resource_location(&self) -> &str {
        self.shared.resource_location()
    }

    /// The parsed and checked `modelDescription.xml`.
    pub fn model_description(&self) -> &ModelDescription {
        self.shared.model_description()
    }

    /// The variable called `name` (error names the variable and the FMU).
    pub fn variable(&self, name: &str) -> Result<&Variable, ImportError> {
        self.shared
            .model_description()
            .variable(name)
            .map_err(ImportError::from)
    }

    /// Value reference of the Real variable `name`.
    pub fn real_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared
            .model_description()
            .real_ref(name)
            .map_err(ImportError::from)
    }

    /// Value reference of the Integer variable `name`.
    pub fn integer_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared
            .model_description()
            .integer_ref(name)
            .map_err(ImportError::from)
    }

    /// Value reference of the Boolean variable `name`.
    pub fn boolean_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared
            .model_description()
            .boolean_ref(name)
            .map_err(ImportError::from)
    }

    /// Value reference of the String variable `name`.
    pub fn string_ref(&self, name: &str) -> Result<ValueReference, ImportError> {
        self.shared
            .model_description()
            .string_ref(name)
            .map_err(ImportError::from)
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
            .model_description()
            .co_simulation
            .capabilities
            .can_be_instantiated_only_once_per_process;
        let previous = self.shared.live_instances.fetch_add(1, Ordering::AcqRel);
        if only_once && previous > 0 {
            self.shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(ImportError::Unsupported {
                fmu: self.shared.label().to_owned(),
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
            .field("path", &self.path())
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
