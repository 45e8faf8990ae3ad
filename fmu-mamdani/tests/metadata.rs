//! The committed model description and the GUID follow from the variable table.
#[test]
fn metadata_is_generated_from_the_variable_table() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription");
    fmi2_cs::xml::check_metadata::<QuadMamdani::QuadMamdani>(&dir, env!("CARGO_PKG_VERSION")).unwrap();
    assert!(controller_core::starts_with(QuadMamdani::MamdaniVar::TABLE, controller_core::Common::TABLE));
}
