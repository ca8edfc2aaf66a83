//! The blocks and dictionaries a DXF R13+ reader needs besides the symbol tables.

use ::dxf::enums::DictionaryDuplicateRecordHandling;
use ::dxf::objects::{Dictionary, Object, ObjectType};
use ::dxf::{Block, Drawing, Handle};

/// Name of the model space's block record and block.
pub(super) const MODEL_SPACE: &str = "*MODEL_SPACE";
/// Name of the paper space's block record and block.
pub(super) const PAPER_SPACE: &str = "*PAPER_SPACE";

/// The handle of the block record `name` (0 if there is none).
pub(super) fn block_record(d: &Drawing, name: &str) -> Handle {
    d.block_records()
        .find(|r| r.name == name)
        .map_or(Handle::empty(), |r| r.handle)
}

/// Adds what a DXF R13+ reader needs besides the symbol tables that `Drawing::new` fills
/// (see the [module docs](self#structure-handles-and-owners)): the empty blocks
/// `*MODEL_SPACE` and `*PAPER_SPACE`, each owned by its block record, and the root dictionary
/// with its entry `ACAD_GROUP`, an empty dictionary that the root owns.
pub(super) fn add_blocks_and_dictionaries(d: &mut Drawing) {
    for (name, paper) in [(MODEL_SPACE, false), (PAPER_SPACE, true)] {
        let mut block = Block {
            name: name.into(),
            is_in_paperspace: paper,
            ..Default::default()
        };
        // `Block::set_owner` needs the drawing and one of its items borrowed mutably at once
        block.__owner_handle = block_record(d, name);
        d.add_block(block);
    }
    // `add_block` adds a block record of the block's name even when there is one: drop the
    // copies (their handles are left unused)
    let names: Vec<String> = d.block_records().map(|r| r.name.clone()).collect();
    for i in (0..names.len()).rev() {
        if names[..i].contains(&names[i]) {
            d.remove_block_record(i);
        }
    }
    let dictionary = || Dictionary {
        duplicate_record_handling: DictionaryDuplicateRecordHandling::KeepExisting,
        ..Default::default()
    };
    // the root dictionary: the first object, owner 0
    let root = d
        .add_object(Object::new(ObjectType::Dictionary(dictionary())))
        .common
        .handle;
    let mut group = Object::new(ObjectType::Dictionary(dictionary()));
    if let Some(item) = d.item_by_handle_mut(root) {
        group.common.set_owner(&item);
    }
    let group = d.add_object(group).common.handle;
    for o in d.objects_mut().filter(|o| o.common.handle == root) {
        if let ObjectType::Dictionary(dict) = &mut o.specific {
            dict.value_handles.insert("ACAD_GROUP".into(), group);
        }
    }
}
